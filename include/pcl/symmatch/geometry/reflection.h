#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <pcl/common/centroid.h>
#include <pcl/point_cloud.h>

namespace pcl {
namespace symmatch {

/** \brief reflected: cloud reflected along axis (0 = x, 1 = y, 2 = z) through the centroid of
 * its finite points, the same points in the same order, so that an index into one is an
 * index into the other. The reflection of SymmetryEstimation and of the evaluation's
 * symmetry task. Returns false, leaving reflected unchanged, when cloud has no finite point.
 * reflected may be cloud itself.
 */
template <typename PointT>
bool
reflectThroughCentroid (const pcl::PointCloud<PointT>& cloud, int axis, pcl::PointCloud<PointT>& reflected)
{
  Eigen::Vector4f centroid;
  if (pcl::compute3DCentroid (cloud, centroid) == 0)
    return false;
  reflected = cloud;
  for (PointT& point : reflected.points)
    point.data[axis] = 2.0f * centroid[axis] - point.data[axis];
  return true;
}

}  // namespace symmatch
}  // namespace pcl
