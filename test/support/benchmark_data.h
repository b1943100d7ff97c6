#pragma once
// Where the suites find the real benchmark data (read-only, never copied): SYMMATCH_DATA, else
// ../shared/data beside the source tree, which test/CMakeLists.txt passes as SYMMATCH_TEST_DATA.

#include <cstdlib>
#include <filesystem>
#include <string>

/** \brief The folder holding the benchmarks, when it holds dataset (faust_r, scape_a, ...);
 * empty when it does not, and the suite skips.
 */
inline std::string
benchmarkData (const std::string& dataset = "faust_r")
{
  const char* variable = std::getenv ("SYMMATCH_DATA");
  const std::string root = variable ? variable : SYMMATCH_TEST_DATA;
  std::error_code code;
  return std::filesystem::is_directory (std::filesystem::path (root) / dataset, code) ? root : std::string ();
}
