#include "support/command_line.h"

#include "common/byte_stream.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string_view>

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
  // Arguments reappear in messages (paths, values): a newline in one would split a message
  // in two. No real path or value needs a control character.
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    if (std::any_of (arg.begin (), arg.end (), [] (char c) { return std::iscntrl (static_cast<unsigned char> (c)); })) {
      error = "argument " + std::to_string (i) + " holds a control character (a newline?): '" +
              printableText (arg, 40) + "'";
      return false;
    }
  }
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

namespace {

/** \brief The value token of option name, or null when the option is absent. */
const char*
optionValue (int argc, const char* const* argv, const std::string& name)
{
  for (int i = 1; i + 1 < argc; ++i)
    if (name == argv[i])
      return argv[i + 1];
  return nullptr;
}

template <typename Number>
std::string
shownNumber (Number number)
{
  std::ostringstream text;
  text << number;
  return text.str ();
}

template <typename Number>
bool
checkRange (const std::string& name, Number minimum, Number maximum, Number number, std::string& error)
{
  if (number < minimum)
    error = name + " must be at least " + shownNumber (minimum) + ", not " + shownNumber (number);
  else if (number > maximum)
    error = name + " must be at most " + shownNumber (maximum) + ", not " + shownNumber (number);
  else
    return true;
  return false;
}

}  // namespace

bool
readNumberOption (int argc, const char* const* argv, const std::string& name, double minimum, double maximum,
                  double& value, std::string& error)
{
  const char* text = optionValue (argc, argv, name);
  if (!text)
    return true;
  char* end = nullptr;
  errno = 0;
  const double number = std::strtod (text, &end);
  if (end == text || *end != '\0' || errno == ERANGE || !std::isfinite (number) ||
      std::isspace (static_cast<unsigned char> (*text))) {
    error = name + " must be a number, not '" + text + "'";
    return false;
  }
  if (!checkRange (name, minimum, maximum, number, error))
    return false;
  value = number;
  return true;
}

bool
readIntegerOption (int argc, const char* const* argv, const std::string& name, long long minimum, long long maximum,
                   long long& value, std::string& error)
{
  const char* text = optionValue (argc, argv, name);
  if (!text)
    return true;
  const char* digits = text + (*text == '-' || *text == '+');
  char* end = nullptr;
  errno = 0;
  const long long number = std::strtoll (text, &end, 10);
  if (!std::isdigit (static_cast<unsigned char> (*digits)) || *end != '\0' || errno == ERANGE) {
    error = name + " must be a whole number, not '" + text + "'";
    return false;
  }
  if (!checkRange (name, minimum, maximum, number, error))
    return false;
  value = number;
  return true;
}

}  // namespace symmatch
}  // namespace pcl
