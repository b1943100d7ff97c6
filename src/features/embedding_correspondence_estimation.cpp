#include <pcl/symmatch/impl/embedding_correspondence_estimation.hpp>

#include <pcl/impl/instantiate.hpp>
#include <pcl/point_types.h>

namespace pcl {
namespace symmatch {

std::vector<int>
toIndexMap (const pcl::Correspondences& correspondences, std::size_t size)
{
  std::vector<int> map (size, -1);
  for (const pcl::Correspondence& c : correspondences)
    if (c.index_query >= 0 && std::size_t (c.index_query) < size)
      map[c.index_query] = c.index_match;
  return map;
}

}  // namespace symmatch
}  // namespace pcl

PCL_INSTANTIATE_PRODUCT (EmbeddingCorrespondenceEstimation,
                         (PCL_SYMMATCH_INPUT_POINT_TYPES)(PCL_SYMMATCH_SIGNATURE_TYPES))
