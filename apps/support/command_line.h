#pragma once

#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief Checks a command line in pcl::console style (options as "-name value", switches as
 * "-name") against the options and switches a program knows, and collects the other
 * arguments. Returns false with a one-line reason for an unknown option, a missing value or
 * an argument holding a control character (which would break that one line wherever the
 * argument is quoted later).
 * Numbers are then read with readNumberOption or readIntegerOption, words with
 * pcl::console::parse_argument.
 */
bool
checkCommandLine (int argc, const char* const* argv, const std::vector<std::string>& options,
                  const std::vector<std::string>& switches, std::vector<std::string>& positional, std::string& error);

/** \brief The value of option name when the command line has it (else value is left as it
 * is), read strictly, which pcl::console::parse_argument does not do (it leaves the default
 * in place of "abc" and reads "12abc" as 12): the whole token must be a finite number in
 * the C locale's strtod form, within [minimum, maximum]. "nan", "inf", "1e999", "12abc" and
 * "" are refused. False with a one-line reason naming the option and its value.
 */
bool
readNumberOption (int argc, const char* const* argv, const std::string& name, double minimum, double maximum,
                  double& value, std::string& error);

/** \brief As readNumberOption, for a whole number: decimal digits with an optional sign. */
bool
readIntegerOption (int argc, const char* const* argv, const std::string& name, long long minimum, long long maximum,
                   long long& value, std::string& error);

}  // namespace symmatch
}  // namespace pcl
