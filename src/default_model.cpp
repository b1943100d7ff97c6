#include <pcl/symmatch/default_model.h>

#include <dlfcn.h>

#include <fstream>

namespace pcl {
namespace symmatch {

std::string
getDefaultModelPath ()
{
  // An installed library finds the model through its own location, so that the install
  // prefix can be chosen (or changed) after the build; a build tree uses the source tree's.
  // Both relative and source paths are set by CMake for this file.
  std::string beside_library;
  Dl_info info;
  if (dladdr (reinterpret_cast<void*> (&getDefaultModelPath), &info) != 0 && info.dli_fname) {
    const std::string library = info.dli_fname;
    const std::size_t slash = library.rfind ('/');
    beside_library = (slash == std::string::npos ? std::string (".") : library.substr (0, slash)) + "/" +
                     SYMMATCH_MODEL_FROM_LIBDIR;
  }
  for (const std::string& path : {beside_library, std::string (SYMMATCH_SOURCE_MODEL)})
    if (!path.empty () && std::ifstream (path).good ())
      return path;
  return std::string ();
}

}  // namespace symmatch
}  // namespace pcl
