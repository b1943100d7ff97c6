#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <pcl/memory.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief Rigid body parts of a SyntheticFigure.
 *
 * Left is the figure's own left, on the +x side; right is on the -x side.
 * \ingroup symmatch
 */
enum class FigurePart : std::uint8_t
{
  Torso,
  Head,
  LeftUpperArm,
  LeftForearm,
  RightUpperArm,
  RightForearm,
  LeftThigh,
  LeftShin,
  RightThigh,
  RightShin
};

/** \brief Number of values of FigurePart; FigurePart values are 0 .. num_figure_parts - 1. */
constexpr std::size_t num_figure_parts = 10;

/** \brief The part that is the mirror image (x -> -x) of \a part: left and right limbs swap,
 * torso and head map to themselves.
 */
FigurePart
getMirrorPart (FigurePart part);

/** \brief Dimensions of a SyntheticFigure, in the units of the generated points.
 *
 * The defaults describe a figure 1.0 unit tall with roughly human ratios. Torso and head are
 * ellipsoids, the limb segments are capsules (a cylinder with hemispherical caps of the same
 * radius around its axis). Heights are measured along +y from the hip joints, which all the
 * joints of the trunk are placed relative to.
 * \ingroup symmatch
 */
struct FigureProportions
{
  /** \brief Semi-axis of the torso ellipsoid along x (half the torso's width). */
  float torso_half_width = 0.12f;
  /** \brief Semi-axis of the torso ellipsoid along y (half the torso's height). */
  float torso_half_height = 0.18f;
  /** \brief Semi-axis of the torso ellipsoid along z (half the torso's depth). */
  float torso_half_depth = 0.07f;
  /** \brief Height of the torso ellipsoid's centre above the hip joints. */
  float torso_center_height = 0.16f;
  /** \brief Height of the neck joint (the head's pivot) above the hip joints. */
  float neck_height = 0.34f;
  /** \brief Distance from the neck joint up to the centre of the head. */
  float head_offset = 0.085f;
  /** \brief Radius of the spherical head. */
  float head_radius = 0.065f;
  /** \brief Distance of each shoulder joint from the mirror plane. */
  float shoulder_half_width = 0.12f;
  /** \brief Height of the shoulder joints above the hip joints. */
  float shoulder_height = 0.27f;
  /** \brief Distance of each hip joint from the mirror plane. */
  float hip_half_width = 0.065f;
  /** \brief Shoulder-to-elbow length of the upper-arm capsule's axis. */
  float upper_arm_length = 0.18f;
  /** \brief Radius of the upper-arm capsule. */
  float upper_arm_radius = 0.035f;
  /** \brief Elbow-to-fingertip-centre length of the forearm capsule's axis (the hand is included). */
  float forearm_length = 0.2f;
  /** \brief Radius of the forearm capsule. */
  float forearm_radius = 0.027f;
  /** \brief Hip-to-knee length of the thigh capsule's axis. */
  float thigh_length = 0.245f;
  /** \brief Radius of the thigh capsule. */
  float thigh_radius = 0.05f;
  /** \brief Knee-to-ankle length of the shin capsule's axis. */
  float shin_length = 0.235f;
  /** \brief Radius of the shin capsule; its lower cap is the foot, touching y = 0 in the rest pose. */
  float shin_radius = 0.03f;

  /** \brief True if every value is finite and strictly positive. */
  bool
  isValid () const;

  /** \brief Standing height in the rest pose, from the soles (y = 0) to the top of the head. */
  float
  getHeight () const;
};

/** \brief Joint angles of a SyntheticFigure, in radians.
 *
 * Per-side arrays are indexed 0 = left (+x), 1 = right (-x). Positive angles mean the same
 * anatomical motion on both sides, so a pose with equal left and right entries and no neck
 * rotation is mirror symmetric. The figure faces +z. A default-constructed pose is the rest
 * pose: an A-pose with straight limbs, the arms slightly away from the torso.
 * \ingroup symmatch
 */
struct FigurePose
{
  /** \brief Raises the arm sideways, away from the body (0 = hanging along the torso). */
  std::array<float, 2> shoulder_abduction{{0.6f, 0.6f}};
  /** \brief Swings the (abducted) arm forward, towards +z; negative swings it back. */
  std::array<float, 2> shoulder_flexion{{0.0f, 0.0f}};
  /** \brief Bends the forearm forward relative to the upper arm. */
  std::array<float, 2> elbow_flexion{{0.0f, 0.0f}};
  /** \brief Spreads the leg sideways, away from the mirror plane. */
  std::array<float, 2> hip_abduction{{0.0f, 0.0f}};
  /** \brief Swings the (abducted) leg forward, towards +z; negative swings it back. */
  std::array<float, 2> hip_flexion{{0.0f, 0.0f}};
  /** \brief Bends the shin backward relative to the thigh. */
  std::array<float, 2> knee_flexion{{0.0f, 0.0f}};
  /** \brief Nods the head forward. */
  float neck_flexion = 0.0f;
  /** \brief Turns the head about the vertical axis, towards the figure's left (+x). */
  float neck_rotation = 0.0f;
  /** \brief Bends the torso (with head and arms) forward about the hip joints; legs stay put. */
  float torso_bend = 0.0f;

  /** \brief The mirror-image pose: left and right angles swapped and the neck rotation negated.
   *
   * A figure in the mirrored pose is the mirror image (x -> -x) of the figure in this pose,
   * with every point moved to its mirror partner's index.
   */
  FigurePose
  mirrored () const;

  /** \brief A random pose drawn deterministically from \a seed.
   *
   * Every angle is drawn uniformly from the part of its joint's human-like range (e.g. the
   * elbow and knee bend only one way) that lies within \a max_angle of its rest value. Left and
   * right are drawn independently, so the pose is not mirror symmetric. Limbs may intersect
   * each other or the torso; that is not checked.
   * \param[in] seed seed of the random generator
   * \param[in] max_angle largest deviation of any angle from the rest pose, in radians;
   * 0 gives the rest pose, infinity the joints' full ranges. A negative or NaN value is reported
   * with PCL_ERROR and the rest pose is returned.
   */
  static FigurePose
  randomPose (std::uint64_t seed, float max_angle = 1.0f);
};

/** \brief A symmetric articulated human-like figure, sampled as a point cloud, with known
 * ground truth for tests and demos.
 *
 * Conventions follow the FAUST benchmark: y is up, x runs from the figure's right (-x) to its
 * left (+x), z from back to front, and the mirror plane of the rest pose is x = 0.
 *
 * The figure is ten rigid parts linked by joints: the hip joints carry the pelvis frame, which
 * the torso bends about (the torso carries the neck and shoulders) and the thighs hang from;
 * the head turns about the neck, each upper arm about its shoulder, forearm about elbow, thigh
 * about hip and shin about knee. The hip joints stay fixed in space, at the height where the
 * straight legs of the rest pose stand on y = 0.
 *
 * The constructor samples the surface points once, in each part's local frame, roughly
 * uniformly by area over all the parts (parts are sampled independently, so where parts
 * overlap at a joint some points lie inside the neighbouring part). Every pose moves the same
 * samples, so point i is the same body location in every pose: the ground-truth
 * correspondence between two poses is the identity.
 *
 * Points come in mirror pairs: the left limbs are sampled and mirrored onto the right ones,
 * the halves x > 0 of torso and head are sampled and mirrored onto x < 0. For an odd number
 * of points the one left over is the top of the head, on the mirror plane, which is its own
 * partner. Point indices are shuffled (deterministically), so the order reveals neither parts
 * nor pairs; use getSymmetry() and getPartLabels().
 *
 * Sampling uses pcl::symmatch::Random (no standard distributions, whose output differs
 * between standard libraries), so a seed gives the same figure on every platform, up to the
 * rounding of the math functions.
 *
 * Invalid input (invalid proportions, no points, or more points than an int can index) is
 * reported with PCL_ERROR and yields an empty figure: isValid() is false, size() is 0 and
 * every point set computed from it is empty.
 * \ingroup symmatch
 */
class SyntheticFigure
{
public:
  using Ptr = shared_ptr<SyntheticFigure>;
  using ConstPtr = shared_ptr<const SyntheticFigure>;

  /** \brief Sample a figure.
   * \param[in] proportions dimensions of the figure
   * \param[in] num_points exact number of points, odd or even
   * \param[in] seed seed of the random generator; equal seeds give equal figures
   */
  SyntheticFigure (const FigureProportions& proportions, std::size_t num_points, std::uint64_t seed);

  /** \brief False if construction was rejected; the figure is then empty. */
  bool
  isValid () const
  {
    return !symmetry_.empty ();
  }

  /** \brief Number of points. */
  std::size_t
  size () const
  {
    return symmetry_.size ();
  }

  /** \brief The dimensions the figure was built with. */
  const FigureProportions&
  getProportions () const
  {
    return proportions_;
  }

  /** \brief For each point i, the index of its mirror partner; applying it twice gives i.
   *
   * In a mirror-symmetric pose (such as the rest pose) the partner of point i is at the
   * mirror image (x -> -x) of point i.
   */
  const std::vector<int>&
  getSymmetry () const
  {
    return symmetry_;
  }

  /** \brief For each point, the part it was sampled on; the partner of a point on part p is on
   * getMirrorPart(p).
   */
  const std::vector<FigurePart>&
  getPartLabels () const
  {
    return labels_;
  }

  /** \brief For each part (indexed by FigurePart), the transform from its local frame to world
   * coordinates in \a pose. The origin of a part's local frame is its joint: the hip-joint
   * midpoint for the torso, the neck for the head, shoulder, elbow, hip and knee for the limbs.
   */
  std::array<Eigen::Isometry3f, num_figure_parts>
  computePartTransforms (const FigurePose& pose) const;

  /** \brief The points of the figure in \a pose, row i = point i (size() x 3).
   *
   * Non-finite angles in \a pose give non-finite coordinates.
   */
  Eigen::MatrixX3f
  computePoints (const FigurePose& pose) const;

  /** \brief The points of the figure in \a pose as an unorganized cloud, in the same order as
   * computePoints().
   * \param[in] pose joint angles
   * \param[out] cloud replaced by the size() points; is_dense is false if any is non-finite
   */
  void
  computeCloud (const FigurePose& pose, pcl::PointCloud<pcl::PointXYZ>& cloud) const;

private:
  FigureProportions proportions_;
  /** \brief Point i in the local frame of its part, row i. */
  Eigen::MatrixX3f local_points_;
  std::vector<int> symmetry_;
  std::vector<FigurePart> labels_;
};

}  // namespace symmatch
}  // namespace pcl
