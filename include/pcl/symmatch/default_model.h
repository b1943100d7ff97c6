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

/** \brief The model the symmetry program (and pcl_symmatch_eval -task symmetry) uses when
  * none is given, found as getDefaultModelPath () finds its own. A symmetry model must have
  * been trained with mirror images (models/README.md); the installed one may be the default
  * model itself. Empty when it is not there.
  */
std::string
getDefaultSymmetryModelPath ();

}  // namespace symmatch
}  // namespace pcl
