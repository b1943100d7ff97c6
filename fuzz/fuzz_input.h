#pragma once
// What the fuzz targets share: the scratch file through which the path-based readers see
// the fuzzer's bytes, and the failure the fuzzer reports when a reader breaks its contract.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

namespace pcl {
namespace symmatch {
namespace fuzz {

/** \brief A path of this process for a scratch file named name: in /dev/shm when it is there
 * (the fuzzer writes a file per input), else in the temporary directory.
 */
inline std::string
scratchPath (const std::string& name)
{
  std::error_code code;
  const std::filesystem::path folder =
      std::filesystem::is_directory ("/dev/shm", code) ? "/dev/shm" : std::filesystem::temp_directory_path (code);
  return (folder / ("pcl_symmatch_fuzz_" + std::to_string (::getpid ()) + "_" + name)).string ();
}

inline void
writeFile (const std::string& path, const std::uint8_t* data, std::size_t size)
{
  std::ofstream out (path, std::ios::binary | std::ios::trunc);
  out.write (reinterpret_cast<const char*> (data), std::streamsize (size));
}

/** \brief A broken contract: says which and aborts, which the fuzzer reports with the input. */
[[noreturn]] inline void
violated (const char* contract, const std::string& detail = std::string ())
{
  std::fprintf (stderr, "contract violated: %s %s\n", contract, detail.c_str ());
  std::abort ();
}

/** \brief The error of a failed read: one line, not empty. */
inline void
checkReason (const std::string& error)
{
  if (error.empty () || error.find ('\n') != std::string::npos)
    violated ("a failure gives one line of reason:", error);
}

}  // namespace fuzz
}  // namespace symmatch
}  // namespace pcl
