#include "support/options.h"
#include <pcl/symmatch/embedding_correspondence_estimation.h>

#include <pcl/console/parse.h>

#include <unistd.h>

#include <algorithm>

namespace pcl {
namespace symmatch {
namespace program {

int
parseArguments (int argc, char** argv, const std::vector<std::string>& options,
                const std::vector<std::string>& switches, std::size_t file_count, const char* files_wanted,
                void (*usage) (const char*), std::vector<std::string>& files)
{
  if (pcl::console::find_switch (argc, argv, "-h") || pcl::console::find_switch (argc, argv, "--help")) {
    usage (argv[0]);
    return 0;
  }
  std::string error;
  if (!checkCommandLine (argc, argv, options, switches, files, error)) {
    pcl::console::print_error ("%s\n", error.c_str ());
    return 1;
  }
  if (files.size () != file_count) {
    pcl::console::print_error ("expected %s, got %zu file arguments (-h for help)\n", files_wanted, files.size ());
    return 1;
  }
  return -1;
}

bool
readChoice (int argc, char** argv, const char* name, const std::vector<std::string>& choices, std::string& value)
{
  std::string word;
  if (pcl::console::parse_argument (argc, argv, name, word) < 0)
    return true;
  if (std::find (choices.begin (), choices.end (), word) != choices.end ()) {
    value = word;
    return true;
  }
  std::string listed;
  for (std::size_t i = 0; i < choices.size (); ++i)
    listed += (i == 0 ? "" : i + 1 == choices.size () ? " or " : ", ") + choices[i];
  pcl::console::print_error ("%s must be %s, not '%s'\n", name, listed.c_str (), word.c_str ());
  return false;
}

bool
readThreads (int argc, char** argv, int& threads)
{
  threads = 0;
  return readOption (argc, argv, "-threads", 0, threads);
}

bool
readMaxDistance (int argc, char** argv, float& distance)
{
  if (pcl::console::find_switch (argc, argv, "-no_match")) {
    if (pcl::console::find_argument (argc, argv, "-max_distance") >= 0) {
      pcl::console::print_error ("-no_match sets the largest descriptor distance: give it or -max_distance\n");
      return false;
    }
    distance = default_no_match_distance;
    return true;
  }
  return readOption (argc, argv, "-max_distance", 0.0f, distance);
}

const char* const max_distance_usage =
    "  -max_distance F    a point whose nearest descriptor is farther than F answers \"no match\" (-1)\n"
    "  -no_match          -max_distance of the default model's measured threshold\n";

bool
readFrameChoice (int argc, char** argv, FrameChoice& choice)
{
  const bool aligned = pcl::console::find_switch (argc, argv, "-aligned"),
             vote = pcl::console::find_switch (argc, argv, "-vote");
  if (aligned && vote) {
    pcl::console::print_error ("-aligned keeps the inputs' axes and -vote chooses among turns: give one of them\n");
    return false;
  }
  choice = aligned ? FrameChoice::INPUT_AXES : vote ? FrameChoice::VOTE : FrameChoice::CHOOSE;
  return true;
}

const char* const frame_choice_usage =
    "  -vote              choose each shape's turn by the vote of 1024 of its points rather than\n"
    "                     512 (a model file of version 3), for a descriptor 1.6 times as slow\n";

bool
readSubsetAveraging (int argc, char** argv, SubsetAveraging& averaging)
{
  if (!readOption (argc, argv, "-average", 0, 1000, averaging.rounds) ||
      !readOption (argc, argv, "-average_points", 1, averaging.points))
    return false;
  if (averaging.rounds == 0 && pcl::console::find_argument (argc, argv, "-average_points") >= 0) {
    pcl::console::print_error ("-average_points sizes the parts of -average: give -average N too\n");
    return false;
  }
  return true;
}

const char* const averaging_usage =
    "  -average N         test-time averaging: each descriptor is the mean of N embeddings, each of\n"
    "                     the point in a random part of its cloud (0, the default: one embedding\n"
    "                     of the whole cloud; with 8, two 5000-point bodies match 7 % better in\n"
    "                     3.7 times the time; doc/benchmarks.md)\n"
    "  -average_points M  points per part of -average (default 1000, as the models were trained)\n";

double
physicalMemoryGb ()
{
  return double (::sysconf (_SC_PHYS_PAGES)) * double (::sysconf (_SC_PAGE_SIZE)) / (1024.0 * 1024.0 * 1024.0);
}

}  // namespace program
}  // namespace symmatch
}  // namespace pcl
