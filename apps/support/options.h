#pragma once
// The programs' command lines: checking them, reading numbers, and the options they share.

#include "support/command_line.h"

#include <pcl/console/print.h>

#include <limits>
#include <string>
#include <type_traits>
#include <vector>

namespace pcl {
namespace symmatch {
namespace program {

/** \brief Handles -h and checks the command line; returns -1 to go on, else the exit code. */
int
parseArguments (int argc, char** argv, const std::vector<std::string>& options,
                const std::vector<std::string>& switches, std::size_t file_count, const char* files_wanted,
                void (*usage) (const char*), std::vector<std::string>& files);

/** \brief Reads the number of option name into value when it is given (readIntegerOption or
 * readNumberOption, by the type of value), at least minimum; false with a one-line error.
 */
template <typename Number>
inline bool
readOption (int argc, char** argv, const char* name, Number minimum, Number& value)
{
  std::string error;
  bool read;
  if constexpr (std::is_integral_v<Number>) {
    const long long maximum = std::numeric_limits<Number>::max () > std::numeric_limits<long long>::max ()
                                  ? std::numeric_limits<long long>::max ()
                                  : (long long)std::numeric_limits<Number>::max ();
    long long number = (long long)value;
    read = readIntegerOption (argc, argv, name, (long long)minimum, maximum, number, error);
    value = Number (number);
  }
  else {
    double number = double (value);
    read = readNumberOption (argc, argv, name, double (minimum), double (std::numeric_limits<Number>::max ()), number,
                             error);
    value = Number (number);
  }
  if (!read)
    pcl::console::print_error ("%s\n", error.c_str ());
  return read;
}

/** \brief Reads -threads (0, the default: all cores); false with a one-line error. */
bool
readThreads (int argc, char** argv, int& threads);

/** \brief This machine's physical memory in GB (GiB), for a default memory limit. */
double
physicalMemoryGb ();

}  // namespace program
}  // namespace symmatch
}  // namespace pcl
