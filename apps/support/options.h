#pragma once
// The programs' command lines: checking them, reading numbers, and the options they share.

#include "support/command_line.h"
#include <pcl/symmatch/embedding_model.h>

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
 * readNumberOption, by the type of value), within [minimum, maximum]; false with a one-line
 * error.
 */
template <typename Number>
inline bool
readOption (int argc, char** argv, const char* name, Number minimum, Number maximum, Number& value)
{
  std::string error;
  bool read;
  if constexpr (std::is_integral_v<Number>) {
    constexpr long long largest = std::numeric_limits<long long>::max ();
    const long long top = std::is_signed_v<Number> || (unsigned long long)maximum <= (unsigned long long)largest
                              ? (long long)maximum
                              : largest;
    long long number = (long long)value;
    read = readIntegerOption (argc, argv, name, (long long)minimum, top, number, error);
    value = Number (number);
  }
  else {
    double number = double (value);
    read = readNumberOption (argc, argv, name, double (minimum), double (maximum), number, error);
    value = Number (number);
  }
  if (!read)
    pcl::console::print_error ("%s\n", error.c_str ());
  return read;
}

/** \brief readOption up to the largest value of the type. */
template <typename Number>
inline bool
readOption (int argc, char** argv, const char* name, Number minimum, Number& value)
{
  return readOption (argc, argv, name, minimum, std::numeric_limits<Number>::max (), value);
}

/** \brief Reads the word of option name into value when it is given (else value is left as it
 * is); false with a one-line error naming the choices ("-task must be match or symmetry, not
 * 'pose'") for a word not among them.
 */
bool
readChoice (int argc, char** argv, const char* name, const std::vector<std::string>& choices, std::string& value);

/** \brief Reads -threads (0, the default: all cores); false with a one-line error. */
bool
readThreads (int argc, char** argv, int& threads);

/** \brief -aligned: FrameChoice::INPUT_AXES (the shapes stand as the model's training shapes
 * did); -vote: FrameChoice::VOTE; else FrameChoice::CHOOSE. False with a one-line error for
 * both at once.
 */
bool
readFrameChoice (int argc, char** argv, FrameChoice& choice);

/** \brief The usage lines of -aligned and -vote. */
extern const char* const frame_choice_usage;

/** \brief Reads -average N (rounds of test-time averaging, 0: none) and -average_points M into
 * averaging (SubsetAveraging; what is not given is left as it is); false with a one-line
 * error for a bad number, or -average_points without -average.
 */
bool
readSubsetAveraging (int argc, char** argv, SubsetAveraging& averaging);

/** \brief The usage lines of -average and -average_points. */
extern const char* const averaging_usage;

/** \brief Reads -max_distance F, or -no_match for default_no_match_distance, into distance
 * (left as it is when neither is given: every point matched); false with a one-line error for
 * a bad number or both at once.
 */
bool
readMaxDistance (int argc, char** argv, float& distance);

/** \brief The usage lines of -max_distance and -no_match. */
extern const char* const max_distance_usage;

/** \brief This machine's physical memory in GB (GiB), for a default memory limit. */
double
physicalMemoryGb ();

}  // namespace program
}  // namespace symmatch
}  // namespace pcl
