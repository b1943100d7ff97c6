#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <Eigen/Core>

#include <array>

namespace pcl {
namespace symmatch {

/** \brief A cloud's own rigid frame, from the second moments of its surface: the frame that
 * InputNormalization::Mode::PRINCIPAL_FRAME brings every cloud to, so that a model sees a
 * shape the same way in whatever rotation and position it was scanned.
 *
 * The moments weigh each point by the surface it stands for (the square of its distance to
 * its principal_frame_neighbours-th nearest neighbour, at most principal_frame_weight_cap times
 * the median), so that a cloud sampled more densely on one side has the frame of its
 * surface, not of its sampling. Second moments leave the signs of the axes open, and the
 * order of two axes of nearly equal spread: principalFrameTurns lists the frames a model must
 * choose among.
 * \ingroup symmatch
 */
struct PrincipalFrame
{
  /** \brief The weighted centroid, in the cloud's coordinates. */
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero ();
  /** \brief A rotation (determinant +1) whose rows are the frame's axes in the cloud's
   * coordinates: y the axis of largest spread, x the middle one, z the smallest; a point p
   * has frame coordinates axes * (p - centroid).
   */
  Eigen::Matrix3d axes = Eigen::Matrix3d::Identity ();
  /** \brief The weighted standard deviations along the frame's x, y and z. */
  Eigen::Vector3d spread = Eigen::Vector3d::Zero ();
  /** \brief The weighted RMS distance to the centroid. */
  double rms = 0.0;
};

/** \brief Neighbour whose distance gives a point's surface weight. */
constexpr int principal_frame_neighbours = 8;
/** \brief Largest weight of a point, in medians: a stray point far from the surface must not
 * turn the frame.
 */
constexpr double principal_frame_weight_cap = 16.0;
/** \brief Points the moments are taken over at most: a larger cloud contributes an even
 * stride of its points, which keeps the frame's cost bounded for any cloud.
 */
constexpr int principal_frame_points = 2048;

/** \brief The principal frame of points (n x 3, finite). Returns false when the cloud has
 * no extent (no point, or all in one place); a cloud on a line or a plane, or with two equal
 * spreads, still gets a frame (its free axes are then any that complete it), as well
 * defined as its shape allows. The neighbour search of the weights runs on threads.
 */
bool
computePrincipalFrame (const Eigen::MatrixXf& points, PrincipalFrame& frame, int threads = 1);

/** \brief The proper rotations of frame coordinates that second moments cannot tell apart:
 * turns by multiples of 90 degrees about y (the signs of x and z, and their order when their
 * spreads are close), each with and without a half turn about z (upside down). The first is
 * the identity. A reflection is never among them: it would swap left and right.
 */
const std::array<Eigen::Matrix3d, 8>&
principalFrameTurns ();

}  // namespace symmatch
}  // namespace pcl
