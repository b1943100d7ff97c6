#include "common/atomic_file.h"
#include "io/reader_support.h"
#include <pcl/symmatch/shape_io.h>

#include <limits>
#include <utility>

namespace pcl {
namespace symmatch {

using namespace detail;

bool
saveIndexMap (const std::string& path, const std::vector<int>& map, std::string& error)
{
  if (map.empty ()) {
    error = "refusing to save an empty index map to '" + path + "'";
    return false;
  }
  std::string text;
  text.reserve (8 * map.size ());
  for (std::size_t i = 0; i < map.size (); ++i) {
    if (map[i] < no_match) {
      error = "refusing to save '" + path + "': entry " + std::to_string (i) + " is negative and not -1 (no match)";
      return false;
    }
    text += std::to_string (map[i]);
    text += '\n';
  }
  return replaceFile (
      path, [&] (int fd, const std::string&, std::string& reason) { return writeAll (fd, text, path, reason); }, error);
}

bool
loadIndexMap (const std::string& path, std::vector<int>& map, std::string& error)
{
  Reporter report (path, error);
  std::string bytes;
  if (!readNonEmptyFile (report, path, bytes))
    return false;
  LineReader lines (bytes);
  std::string_view line;
  Tokens tokens;
  std::vector<int> entries;
  while (lines.next (line)) {
    const std::size_t at = lines.number ();
    splitTokens (line, tokens);
    if (tokens.size () != 1)
      return report.failAt (at, tokens.empty ()
                                    ? "empty line"
                                    : "expected one index, found " + std::to_string (tokens.size ()) + " values");
    if (tokens[0] == "-1") {
      entries.push_back (no_match);
      continue;
    }
    std::uint64_t value;
    if (!parseCount (report, at, tokens[0], "index", value))
      return false;
    if (value > static_cast<std::uint64_t> (std::numeric_limits<int>::max ()))
      return report.failAt (at, "index " + shown (tokens[0]) + " is too large");
    entries.push_back (static_cast<int> (value));
  }
  map = std::move (entries);
  return true;
}

}  // namespace symmatch
}  // namespace pcl
