#pragma once

#include <string>

namespace pcl {
namespace symmatch {

/** \brief The model the apps use when none is given: the one installed with the library, or,
  * in a build tree that is not installed, the one in the source tree. Empty when neither
  * exists.
  */
std::string
getDefaultModelPath ();

}  // namespace symmatch
}  // namespace pcl
