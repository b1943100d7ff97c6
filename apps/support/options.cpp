#include "support/options.h"

#include <pcl/console/parse.h>

#include <unistd.h>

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
readThreads (int argc, char** argv, int& threads)
{
  threads = 0;
  return readOption (argc, argv, "-threads", 0, threads);
}

double
physicalMemoryGb ()
{
  return double (::sysconf (_SC_PHYS_PAGES)) * double (::sysconf (_SC_PAGE_SIZE)) / (1024.0 * 1024.0 * 1024.0);
}

}  // namespace program
}  // namespace symmatch
}  // namespace pcl
