#include <pcl/symmatch/impl/symmetry_estimation.hpp>

#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

PCL_INSTANTIATE_PRODUCT (SymmetryEstimation, (PCL_SYMMATCH_INPUT_POINT_TYPES)(PCL_SYMMATCH_SIGNATURE_TYPES))
