#include <pcl/symmatch/command_line.h>

#include <algorithm>
#include <cctype>

namespace pcl {
namespace symmatch {

bool
checkCommandLine (int argc, const char* const* argv, const std::vector<std::string>& options,
                  const std::vector<std::string>& switches, std::vector<std::string>& positional, std::string& error)
{
  const auto known = [] (const std::vector<std::string>& list, const std::string& arg) {
    return std::find (list.begin (), list.end (), arg) != list.end ();
  };
  positional.clear ();
  std::vector<std::string> seen;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    // A lone "-" or a negative number is an ordinary argument, not an option.
    const bool is_option = arg.size () > 1 && arg[0] == '-' && !(std::isdigit (arg[1]) || arg[1] == '.');
    if (!is_option) {
      positional.push_back (arg);
      continue;
    }
    // Given twice, an option is ambiguous: PCL's parser would silently take the first.
    if (known (seen, arg)) {
      error = "option " + arg + " given twice";
      return false;
    }
    seen.push_back (arg);
    if (known (switches, arg))
      continue;
    if (!known (options, arg)) {
      error = "unknown option " + arg + " (-h lists the options)";
      return false;
    }
    if (++i == argc) {
      error = "option " + arg + " needs a value";
      return false;
    }
  }
  return true;
}

}  // namespace symmatch
}  // namespace pcl
