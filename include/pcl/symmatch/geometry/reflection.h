#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <pcl/common/centroid.h>
#include <pcl/common/point_tests.h>
#include <pcl/point_cloud.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <vector>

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

/** \brief The plane of the reflection that a self-map (self_map[i]: the point symmetric to
 * point i, -1 for none) says the cloud has, as (n, d) with n a unit normal and n.p + d = 0 on
 * the plane: n is the direction along which the map's pairs lie (the principal direction of
 * their differences) and d puts the plane through their midpoints (the median offset, so that
 * a few wrong pairs do not move it). The normal's largest coordinate is made positive, so the
 * same map always gives the same sign. Returns false, leaving plane unchanged, when no pair
 * joins two distinct finite points.
 */
template <typename PointT>
bool
fitSymmetryPlane (const pcl::PointCloud<PointT>& cloud, const std::vector<int>& self_map, Eigen::Vector4f& plane)
{
  Eigen::Matrix3d spread = Eigen::Matrix3d::Zero ();
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> pairs;
  for (std::size_t i = 0; i < self_map.size () && i < cloud.size (); ++i) {
    const int j = self_map[i];
    if (j < 0 || std::size_t (j) >= cloud.size () || !isXYZFinite (cloud[i]) || !isXYZFinite (cloud[std::size_t (j)]))
      continue;
    const Eigen::Vector3d a = cloud[i].getVector3fMap ().template cast<double> ();
    const Eigen::Vector3d b = cloud[std::size_t (j)].getVector3fMap ().template cast<double> ();
    if ((a - b).squaredNorm () == 0.0)
      continue;
    spread += (a - b) * (a - b).transpose ();
    pairs.emplace_back (a, b);
  }
  if (pairs.empty ())
    return false;
  Eigen::Vector3d normal =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> (spread).eigenvectors ().col (2).normalized ();
  Eigen::Index largest;
  normal.cwiseAbs ().maxCoeff (&largest);
  if (normal[largest] < 0)
    normal = -normal;
  std::vector<double> offsets;
  offsets.reserve (pairs.size ());
  for (const auto& pair : pairs)
    offsets.push_back (normal.dot (0.5 * (pair.first + pair.second)));
  std::nth_element (offsets.begin (), offsets.begin () + std::ptrdiff_t (offsets.size () / 2), offsets.end ());
  plane << normal.cast<float> (), float (-offsets[offsets.size () / 2]);
  return true;
}

}  // namespace symmatch
}  // namespace pcl
