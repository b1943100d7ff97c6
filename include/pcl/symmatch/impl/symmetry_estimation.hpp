#pragma once

#include <pcl/symmatch/geometry/reflection.h>
#include <pcl/symmatch/impl/embedding_correspondence_estimation.hpp>
#include <pcl/symmatch/symmetry_estimation.h>

#include <pcl/console/print.h>

namespace pcl {
namespace symmatch {

template <typename PointT, typename DescriptorT>
bool
SymmetryEstimation<PointT, DescriptorT>::setAxis (int axis)
{
  if (axis < 0 || axis > 2) {
    PCL_ERROR ("[pcl::symmatch::SymmetryEstimation::setAxis] the axis must be 0 (x), 1 (y) or 2 (z), not %d\n", axis);
    return false;
  }
  axis_ = axis;
  return true;
}

template <typename PointT, typename DescriptorT>
bool
SymmetryEstimation<PointT, DescriptorT>::compute (pcl::Correspondences& correspondences, std::vector<int>& self_map)
{
  correspondences.clear ();
  self_map.clear ();
  plane_.setZero ();
  if (!cloud_) {
    PCL_ERROR ("[pcl::symmatch::SymmetryEstimation::compute] no input cloud\n");
    return false;
  }
  const auto reflected = std::make_shared<PointCloud> ();
  if (!reflectThroughCentroid (*cloud_, axis_, *reflected)) {
    PCL_ERROR ("[pcl::symmatch::SymmetryEstimation::compute] the cloud has no finite point\n");
    return false;
  }
  matcher_.setInputSource (cloud_);
  matcher_.setInputTarget (reflected);
  if (!matcher_.compute (correspondences))
    return false;
  self_map = toIndexMap (correspondences, cloud_->size ());
  if (!fitSymmetryPlane (*cloud_, self_map, plane_))
    plane_.setZero ();
  return true;
}

}  // namespace symmatch
}  // namespace pcl

#define PCL_INSTANTIATE_SymmetryEstimation(T, DescriptorT)                                                             \
  template class pcl::symmatch::SymmetryEstimation<T, DescriptorT>;
