#pragma once
// Rigid registration from descriptors: PCL's SampleConsensusPrerejective, fed the learned
// descriptor or PCL's own, so that the two are compared in the pipeline a PCL user runs.

#include <pcl/symmatch/data/dataset.h>
#include <pcl/symmatch/eigen_abi.h>
#include <pcl/symmatch/point_types.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <string>

namespace pcl {
namespace symmatch {

/** \brief The settings of SampleConsensusPrerejective; lengths are fractions of a unit given
 * per pair (the evaluation's sqrt (surface area)). The defaults are PCL's tutorial settings
 * ("Robust pose estimation of rigid objects") with the inlier distance for two poses of one
 * body, whose limbs do not follow a rigid motion.
 * \ingroup symmatch
 */
struct RigidAlignmentOptions
{
  /** \brief Sample consensus iterations. */
  int iterations = 10000;
  /** \brief The source takes part by an even stride of at most this many of its points:
   * every iteration that passes the rejection counts the inliers of each of them.
   */
  int source_points = 500;
  /** \brief Each sampled point takes one of this many nearest descriptors at random. */
  int correspondence_randomness = 5;
  /** \brief Edge-length ratio under which a sample's correspondences are rejected. */
  float similarity = 0.9f;
  /** \brief A transformed source point is an inlier within this distance, times the unit. */
  double inlier_distance = 0.05;
  /** \brief The fraction of inliers a pose needs to be accepted. */
  float inlier_fraction = 0.25f;
  /** \brief Seed of the sampling (the C library's generator, which PCL's uses). */
  unsigned seed = 0;
};

/** \brief What an alignment found: the motion of the source onto the target, and the
 * fraction of the source points that took part that it brings within the inlier distance.
 * \ingroup symmatch
 */
struct RigidAlignment
{
  Eigen::Matrix4f transformation = Eigen::Matrix4f::Identity ();
  float inlier_fraction = 0.0f;
  /** \brief False when no pose had options.inlier_fraction of inliers. */
  bool converged = false;
};

/** \brief Aligns source onto target with SampleConsensusPrerejective on the given per-point
 * descriptors (one per point of each cloud), the source by options.source_points of its
 * points. Returns false with a one-line reason for clouds and descriptors of different
 * sizes, empty clouds, a unit that is not positive or fewer than 3 source points; an
 * alignment that does not converge is not an error. The library instantiates it for
 * SymmatchSignature20, FPFHSignature33 and SHOT352; for another descriptor include
 * impl/rigid_alignment.hpp.
 */
template <typename DescriptorT>
bool
alignRigidly (const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& source,
              const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& target,
              const pcl::PointCloud<DescriptorT>& source_descriptors,
              const pcl::PointCloud<DescriptorT>& target_descriptors, double unit, const RigidAlignmentOptions& options,
              RigidAlignment& alignment, std::string& error);

/** \brief The rotation that best brings from's pose onto to's (least squares over their
 * ground-truth rows, Umeyama without scale): the truth a rigid alignment of two poses of one
 * body is measured against, since two poses need not stand alike (a body bent over does
 * not). Identity when the shapes have no rows.
 */
Eigen::Matrix3f
poseRotation (const DatasetShape& from, const DatasetShape& to);

/** \brief The angle, in degrees, of the rotation that takes b to a (of a b^T). */
double
rotationAngleDegrees (const Eigen::Matrix3f& a, const Eigen::Matrix3f& b);

}  // namespace symmatch
}  // namespace pcl
