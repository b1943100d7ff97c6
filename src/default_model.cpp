#include <pcl/symmatch/default_model.h>

#include <fstream>

namespace pcl {
namespace symmatch {

std::string
getDefaultModelPath ()
{
  // Both paths are set by CMake for this file.
  for (const char* path : {SYMMATCH_INSTALLED_MODEL, SYMMATCH_SOURCE_MODEL})
    if (std::ifstream (path).good ())
      return path;
  return std::string ();
}

}  // namespace symmatch
}  // namespace pcl
