#include <pcl/symmatch/impl/embedding_correspondence_estimation.hpp>
#include <pcl/symmatch/impl/symmetry_estimation.hpp>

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

#define PCL_SYMMATCH_INSTANTIATE_MATCHING(POINT, DESCRIPTOR)                                                           \
  template class EmbeddingCorrespondenceEstimation<POINT, DESCRIPTOR>;                                                 \
  template class SymmetryEstimation<POINT, DESCRIPTOR>;
#define PCL_SYMMATCH_INSTANTIATE_MATCHING_FOR(POINT)                                                                   \
  PCL_SYMMATCH_INSTANTIATE_MATCHING (POINT, pcl::SymmatchSignature20)                                                  \
  PCL_SYMMATCH_INSTANTIATE_MATCHING (POINT, pcl::SymmatchSignature40)                                                  \
  PCL_SYMMATCH_INSTANTIATE_MATCHING (POINT, pcl::SymmatchSignature60)

PCL_SYMMATCH_INSTANTIATE_MATCHING_FOR (pcl::PointXYZ)
PCL_SYMMATCH_INSTANTIATE_MATCHING_FOR (pcl::PointXYZRGB)
PCL_SYMMATCH_INSTANTIATE_MATCHING_FOR (pcl::PointXYZI)
PCL_SYMMATCH_INSTANTIATE_MATCHING_FOR (pcl::PointNormal)

}  // namespace symmatch
}  // namespace pcl
