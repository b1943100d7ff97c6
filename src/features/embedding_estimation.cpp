#include <pcl/symmatch/impl/embedding_estimation.hpp>

#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

// PCL instantiates Feature for its own descriptor types only, and compute () is Feature's.
#define PCL_INSTANTIATE_Feature(T, OutT) template class pcl::Feature<T, OutT>;
PCL_INSTANTIATE_PRODUCT (Feature, (PCL_SYMMATCH_INPUT_POINT_TYPES)(PCL_SYMMATCH_SIGNATURE_TYPES))
PCL_INSTANTIATE_PRODUCT (EmbeddingEstimation, (PCL_SYMMATCH_INPUT_POINT_TYPES)(PCL_SYMMATCH_SIGNATURE_TYPES))
