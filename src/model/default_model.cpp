#include "common/whole_file.h"
#include <pcl/symmatch/default_model.h>

#include <dlfcn.h>
#include <unistd.h>

namespace pcl {
namespace symmatch {

namespace {

/** \brief The installed model at from_libdir (relative to this library's folder), else the
 * source tree's, else empty.
 */
std::string
findModel (const std::string& from_libdir, const std::string& in_source)
{
  // An installed library finds the model through its own location, so that the install
  // prefix can be chosen (or changed) after the build; a build tree uses the source tree's.
  // Both relative and source paths are set by CMake for this file.
  std::string beside_library;
  Dl_info info;
  if (dladdr (reinterpret_cast<void*> (&getDefaultModelPath), &info) != 0 && info.dli_fname) {
    const std::string library = info.dli_fname;
    const std::size_t slash = library.rfind ('/');
    beside_library = (slash == std::string::npos ? std::string (".") : library.substr (0, slash)) + "/" + from_libdir;
  }
  for (const std::string& path : {beside_library, in_source})
    if (!path.empty ()) {
      std::string ignored;
      const int fd = openRegularFile (path, ignored);
      if (fd >= 0) {
        ::close (fd);
        return path;
      }
    }
  return std::string ();
}

}  // namespace

std::string
getDefaultModelPath ()
{
  return findModel (SYMMATCH_MODEL_FROM_LIBDIR, SYMMATCH_SOURCE_MODEL);
}

std::string
getDefaultSymmetryModelPath ()
{
  return findModel (SYMMATCH_SYMMETRY_MODEL_FROM_LIBDIR, SYMMATCH_SOURCE_SYMMETRY_MODEL);
}

}  // namespace symmatch
}  // namespace pcl
