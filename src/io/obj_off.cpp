#include "io/shape_formats.h"

#include <algorithm>
#include <limits>

namespace pcl {
namespace symmatch {
namespace detail {

namespace {

enum class Next
{
  kLine,
  kEnd,
  kError
};

/** \brief The tokens of the next line that has any after its '#' comment is cut; binary data
 * is an error.
 */
Next
nextTokens (Reporter& report, LineReader& lines, Tokens& tokens, const char* format)
{
  std::string_view line;
  while (lines.next (line)) {
    if (isBinary (line)) {
      report.failAt (lines.number (), std::string ("binary data; not a text ") + format + " file");
      return Next::kError;
    }
    splitTokens (withoutComment (line), tokens);
    if (!tokens.empty ())
      return Next::kLine;
  }
  return Next::kEnd;
}

/** \brief The vertex of a line whose first three tokens are its coordinates; any further
 * tokens (colours, normals, a weight) must be numbers.
 */
bool
vertexLine (Reporter& report, std::size_t line, const Tokens& tokens, std::size_t first, Cloud& cloud)
{
  if (tokens.size () < first + 3)
    return report.failAt (line,
                          "a vertex needs 3 coordinates, the line has " + std::to_string (tokens.size () - first));
  float coordinates[3] = {0.0f, 0.0f, 0.0f};
  for (int axis = 0; axis < 3; ++axis)
    if (!parseCoordinate (report, line, tokens[first + axis], coordinates[axis]))
      return false;
  for (std::size_t t = first + 3; t < tokens.size (); ++t)
    if (!checkNumber (report, line, tokens[t]))
      return false;
  return addVertex (report, line, coordinates, cloud);
}

}  // namespace

bool
readObj (Reporter& report, std::string_view bytes, Cloud& cloud)
{
  LineReader lines (bytes);
  Tokens tokens;
  Next next;
  while ((next = nextTokens (report, lines, tokens, "OBJ")) == Next::kLine)
    if (tokens[0] == "v" && !vertexLine (report, lines.number (), tokens, 1, cloud))
      return false;
  return next == Next::kEnd;
}

bool
readOffMesh (Reporter& report, std::string_view bytes, Cloud& cloud, std::vector<Eigen::Vector3i>* triangles)
{
  LineReader lines (bytes);
  Tokens tokens;
  Next next = nextTokens (report, lines, tokens, "OFF");
  if (next != Next::kLine)
    return next == Next::kError ? false : report.fail ("bad header: no OFF line");
  std::size_t at = lines.number ();
  std::string_view head = tokens[0];
  auto take = [&head] (std::string_view prefix) {
    const bool found = head.substr (0, prefix.size ()) == prefix;
    if (found)
      head.remove_prefix (prefix.size ());
    return found;
  };
  take ("ST");
  take ("C");
  take ("N");
  const bool four_dimensional = take ("4");
  const bool n_dimensional = take ("n");
  if (!take ("OFF") || head.find_first_not_of ("0123456789") != std::string_view::npos)
    return report.failAt (at, "bad header: expected OFF (or COFF, NOFF, STOFF...), found " + shown (tokens[0]));
  if (four_dimensional || n_dimensional)
    return report.failAt (at, shown (tokens[0]) + " is not a 3-D OFF file; not supported");
  if (std::find (tokens.begin (), tokens.end (), "BINARY") != tokens.end ())
    return report.failAt (at, "binary OFF is not supported; convert it to ASCII OFF");
  // Counts may follow on the header line, even glued to it ("OFF1234 ...", seen in ModelNet).
  Tokens counts (tokens.begin () + 1, tokens.end ());
  if (!head.empty ())
    counts.insert (counts.begin (), head);
  if (counts.empty ()) {
    next = nextTokens (report, lines, tokens, "OFF");
    if (next != Next::kLine)
      return next == Next::kError ? false : report.fail ("bad header: no vertex, face and edge counts");
    at = lines.number ();
    counts = tokens;
  }
  if (counts.size () != 3)
    return report.failAt (at, "bad header: expected 'vertices faces edges', found " + std::to_string (counts.size ()) +
                                  " values");
  std::uint64_t vertices, faces, edges;
  if (!parseCount (report, at, counts[0], "vertex count", vertices) ||
      !parseCount (report, at, counts[1], "face count", faces) ||
      !parseCount (report, at, counts[2], "edge count", edges))
    return false;
  // A vertex line takes at least 6 bytes ("0 0 0\n"), a face line 4 ("1 0\n"), the last line
  // end is optional.
  const std::uint64_t available = lines.remaining ();
  if (!fits (vertices, 6, available + 1) || !fits (faces, 4, available + 1) || 6 * vertices + 4 * faces > available + 1)
    return report.failAt (at, "truncated or corrupted: the header declares " + std::to_string (vertices) +
                                  " vertices and " + std::to_string (faces) + " faces, more than the " +
                                  std::to_string (available) + " bytes after it can hold");
  // Eigen::Vector3i holds int indices.
  if (triangles && vertices > static_cast<std::uint64_t> (std::numeric_limits<int>::max ()))
    return report.failAt (at, "vertex count " + std::to_string (vertices) + " is too large for a mesh");
  cloud.reserve (vertices);
  std::vector<int> polygon;
  for (std::uint64_t v = 0; v < vertices; ++v) {
    next = nextTokens (report, lines, tokens, "OFF");
    if (next != Next::kLine)
      return next == Next::kError ? false
                                  : report.fail ("truncated: the header declares " + std::to_string (vertices) +
                                                 " vertices, the file has " + std::to_string (v));
    if (!vertexLine (report, lines.number (), tokens, 0, cloud))
      return false;
  }
  for (std::uint64_t f = 0; f < faces; ++f) {
    next = nextTokens (report, lines, tokens, "OFF");
    if (next != Next::kLine)
      return next == Next::kError ? false
                                  : report.fail ("truncated: the header declares " + std::to_string (faces) +
                                                 " faces, the file has " + std::to_string (f));
    at = lines.number ();
    std::uint64_t corners, index;
    if (!parseCount (report, at, tokens[0], "face size", corners))
      return false;
    if (corners > tokens.size () - 1)
      return report.failAt (at, "a face of " + std::to_string (corners) + " vertices lists " +
                                    std::to_string (tokens.size () - 1) + " values");
    if (triangles && corners < 3)
      return report.failAt (at, "a face of " + std::to_string (corners) + " vertices is not a polygon");
    polygon.clear ();
    for (std::size_t t = 1; t < tokens.size (); ++t) {
      if (t > corners) {
        if (!checkNumber (report, at, tokens[t]))  // a face colour
          return false;
      }
      else if (!parseCount (report, at, tokens[t], "vertex index", index))
        return false;
      else if (index >= vertices)
        return report.failAt (at, "vertex index " + std::to_string (index) + " is out of range (" +
                                      std::to_string (vertices) + " vertices)");
      else if (triangles)
        polygon.push_back (static_cast<int> (index));  // vertices <= INT_MAX was checked
    }
    if (!triangles)
      continue;
    for (std::size_t a = 0; a < polygon.size (); ++a)
      for (std::size_t b = a + 1; b < polygon.size (); ++b)
        if (polygon[a] == polygon[b])
          return report.failAt (at, "degenerate face: vertex " + std::to_string (polygon[a]) + " appears twice");
    for (std::size_t corner = 2; corner < polygon.size (); ++corner)
      triangles->emplace_back (polygon[0], polygon[corner - 1], polygon[corner]);
  }
  next = nextTokens (report, lines, tokens, "OFF");
  if (next == Next::kLine)
    return report.failAt (lines.number (), "data after the declared vertices and faces");
  return next == Next::kEnd;
}

bool
readOff (Reporter& report, std::string_view bytes, Cloud& cloud)
{
  return readOffMesh (report, bytes, cloud, nullptr);
}

}  // namespace detail
}  // namespace symmatch
}  // namespace pcl
