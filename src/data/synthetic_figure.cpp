#include <pcl/symmatch/data/synthetic_figure.h>

#include "common/random.h"
#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace pcl {
namespace symmatch {

namespace {

constexpr double two_pi = 6.283185307179586476925;

/** \brief Uniform on the unit sphere (Archimedes: the height is uniform). */
Eigen::Vector3d
sampleUnitSphere (Random& random)
{
  const double y = 2.0 * random.uniform () - 1.0;
  const double phi = two_pi * random.uniform ();
  const double r = std::sqrt (std::max (0.0, 1.0 - y * y));
  return {r * std::cos (phi), y, r * std::sin (phi)};
}

/** \brief Uniform by area on a capsule whose axis runs from the origin to (0, -length, 0). */
Eigen::Vector3d
sampleCapsule (double length, double radius, Random& random)
{
  const double side_area = two_pi * radius * length;
  const double caps_area = 2.0 * two_pi * radius * radius;
  if (random.uniform () * (side_area + caps_area) < side_area) {
    const double phi = two_pi * random.uniform ();
    return {radius * std::cos (phi), -length * random.uniform (), radius * std::sin (phi)};
  }
  // Both caps together form one sphere; its lower half belongs to the distal end.
  Eigen::Vector3d point = radius * sampleUnitSphere (random);
  if (point.y () < 0.0)
    point.y () -= length;
  return point;
}

/** \brief Uniform by area on the half x >= 0 of an origin-centred ellipsoid. */
Eigen::Vector3d
sampleHalfEllipsoid (const Eigen::Vector3d& radii, Random& random)
{
  // Scaling the unit sphere by the radii stretches its area element at u by a factor
  // proportional to |u ./ radii|; rejection against the largest such factor undoes it.
  const double max_stretch = 1.0 / radii.minCoeff ();
  for (;;) {
    const Eigen::Vector3d u = sampleUnitSphere (random);
    if (random.uniform () * max_stretch < u.cwiseQuotient (radii).norm ()) {
      Eigen::Vector3d point = radii.cwiseProduct (u);
      // The ellipsoid is symmetric in x, so folding keeps the density uniform.
      point.x () = std::abs (point.x ());
      return point;
    }
  }
}

/** \brief Area of a capsule with the given axis length and radius. */
double
capsuleArea (double length, double radius)
{
  return two_pi * radius * length + 2.0 * two_pi * radius * radius;
}

/** \brief Area of an ellipsoid by Thomsen's formula (relative error below 1.1%). */
double
ellipsoidArea (const Eigen::Vector3d& radii)
{
  const double p = 1.6075;
  const Eigen::Vector3d r = radii.array ().pow (p);
  const double mean = (r.x () * r.y () + r.x () * r.z () + r.y () * r.z ()) / 3.0;
  return 2.0 * two_pi * std::pow (mean, 1.0 / p);
}

Eigen::Vector3d
torsoRadii (const FigureProportions& proportions)
{
  return {proportions.torso_half_width, proportions.torso_half_height, proportions.torso_half_depth};
}

Eigen::Vector3d
headRadii (const FigureProportions& proportions)
{
  return Eigen::Vector3d::Constant (proportions.head_radius);
}

/** \brief The parts sampled directly; the others are their mirror images. For torso and head
 * only the half x >= 0 is sampled.
 */
constexpr std::array<FigurePart, 6> sampled_parts{{FigurePart::Torso, FigurePart::Head, FigurePart::LeftUpperArm,
                                                   FigurePart::LeftForearm, FigurePart::LeftThigh,
                                                   FigurePart::LeftShin}};

/** \brief Area of the sampled region of one of sampled_parts. */
double
sampledArea (FigurePart part, const FigureProportions& proportions)
{
  switch (part) {
  case FigurePart::Torso:
    return 0.5 * ellipsoidArea (torsoRadii (proportions));
  case FigurePart::Head:
    return 0.5 * ellipsoidArea (headRadii (proportions));
  case FigurePart::LeftUpperArm:
    return capsuleArea (proportions.upper_arm_length, proportions.upper_arm_radius);
  case FigurePart::LeftForearm:
    return capsuleArea (proportions.forearm_length, proportions.forearm_radius);
  case FigurePart::LeftThigh:
    return capsuleArea (proportions.thigh_length, proportions.thigh_radius);
  default:
    return capsuleArea (proportions.shin_length, proportions.shin_radius);
  }
}

/** \brief One local-frame sample on one of sampled_parts. */
Eigen::Vector3d
sampleLocal (FigurePart part, const FigureProportions& proportions, Random& random)
{
  switch (part) {
  case FigurePart::Torso:
    return sampleHalfEllipsoid (torsoRadii (proportions), random) +
           Eigen::Vector3d (0.0, proportions.torso_center_height, 0.0);
  case FigurePart::Head:
    return sampleHalfEllipsoid (headRadii (proportions), random) + Eigen::Vector3d (0.0, proportions.head_offset, 0.0);
  case FigurePart::LeftUpperArm:
    return sampleCapsule (proportions.upper_arm_length, proportions.upper_arm_radius, random);
  case FigurePart::LeftForearm:
    return sampleCapsule (proportions.forearm_length, proportions.forearm_radius, random);
  case FigurePart::LeftThigh:
    return sampleCapsule (proportions.thigh_length, proportions.thigh_radius, random);
  default:
    return sampleCapsule (proportions.shin_length, proportions.shin_radius, random);
  }
}

/** \brief Split \a total among sampled_parts in proportion to their areas, by largest
 * remainder, so the counts add up exactly and do not depend on the random sequence.
 */
std::array<std::size_t, sampled_parts.size ()>
allocateSamples (std::size_t total, const FigureProportions& proportions)
{
  std::array<double, sampled_parts.size ()> areas;
  for (std::size_t k = 0; k < sampled_parts.size (); ++k)
    areas[k] = sampledArea (sampled_parts[k], proportions);
  const double area_sum = std::accumulate (areas.begin (), areas.end (), 0.0);

  std::array<std::size_t, sampled_parts.size ()> counts;
  std::array<double, sampled_parts.size ()> remainders;
  std::size_t assigned = 0;
  for (std::size_t k = 0; k < sampled_parts.size (); ++k) {
    const double exact = static_cast<double> (total) * areas[k] / area_sum;
    counts[k] = static_cast<std::size_t> (exact);
    remainders[k] = exact - static_cast<double> (counts[k]);
    assigned += counts[k];
  }
  std::array<std::size_t, sampled_parts.size ()> order;
  std::iota (order.begin (), order.end (), std::size_t{0});
  std::stable_sort (order.begin (), order.end (),
                    [&] (std::size_t a, std::size_t b) { return remainders[a] > remainders[b]; });
  // The shortfall is the sum of the fractional parts, so each part gains at most one.
  for (std::size_t k = 0; assigned < total; ++k, ++assigned)
    ++counts[order[k]];
  return counts;
}

/** \brief Joint range of a per-side angle of FigurePose, for randomPose(). */
struct SideJointRange
{
  std::array<float, 2> FigurePose::*angles;
  float lower;
  float upper;
};

/** \brief Joint range of a central angle of FigurePose, for randomPose(). */
struct CentralJointRange
{
  float FigurePose::*angle;
  float lower;
  float upper;
};

// Roughly human ranges of motion; each contains the rest value.
constexpr std::array<SideJointRange, 6> side_joint_ranges{{
    {&FigurePose::shoulder_abduction, 0.2f, 2.6f},
    {&FigurePose::shoulder_flexion, -0.8f, 2.6f},
    {&FigurePose::elbow_flexion, 0.0f, 2.4f},
    {&FigurePose::hip_abduction, -0.1f, 0.8f},
    {&FigurePose::hip_flexion, -0.4f, 1.6f},
    {&FigurePose::knee_flexion, 0.0f, 2.2f},
}};

constexpr std::array<CentralJointRange, 3> central_joint_ranges{{
    {&FigurePose::neck_flexion, -0.5f, 0.7f},
    {&FigurePose::neck_rotation, -1.2f, 1.2f},
    {&FigurePose::torso_bend, -0.3f, 0.9f},
}};

/** \brief Uniform in the part of [lower, upper] within \a max_angle of \a rest. */
float
drawAngle (float rest, float lower, float upper, float max_angle, Random& random)
{
  const double low = std::max<double> (lower, static_cast<double> (rest) - max_angle);
  const double high = std::min<double> (upper, static_cast<double> (rest) + max_angle);
  return static_cast<float> (low + (high - low) * random.uniform ());
}

}  // namespace

FigurePart
getMirrorPart (FigurePart part)
{
  switch (part) {
  case FigurePart::LeftUpperArm:
    return FigurePart::RightUpperArm;
  case FigurePart::LeftForearm:
    return FigurePart::RightForearm;
  case FigurePart::RightUpperArm:
    return FigurePart::LeftUpperArm;
  case FigurePart::RightForearm:
    return FigurePart::LeftForearm;
  case FigurePart::LeftThigh:
    return FigurePart::RightThigh;
  case FigurePart::LeftShin:
    return FigurePart::RightShin;
  case FigurePart::RightThigh:
    return FigurePart::LeftThigh;
  case FigurePart::RightShin:
    return FigurePart::LeftShin;
  default:
    return part;
  }
}

bool
FigureProportions::isValid () const
{
  const std::array<float, 18> values{{torso_half_width, torso_half_height, torso_half_depth, torso_center_height,
                                      neck_height, head_offset, head_radius, shoulder_half_width, shoulder_height,
                                      hip_half_width, upper_arm_length, upper_arm_radius, forearm_length,
                                      forearm_radius, thigh_length, thigh_radius, shin_length, shin_radius}};
  return std::all_of (values.begin (), values.end (),
                      [] (float value) { return std::isfinite (value) && value > 0.0f; });
}

float
FigureProportions::getHeight () const
{
  return shin_radius + shin_length + thigh_length + neck_height + head_offset + head_radius;
}

FigurePose
FigurePose::mirrored () const
{
  FigurePose pose = *this;
  for (const auto& range : side_joint_ranges)
    std::swap ((pose.*range.angles)[0], (pose.*range.angles)[1]);
  pose.neck_rotation = -neck_rotation;
  return pose;
}

FigurePose
FigurePose::randomPose (std::uint64_t seed, float max_angle)
{
  FigurePose pose;
  if (std::isnan (max_angle) || max_angle < 0.0f) {
    PCL_ERROR ("[pcl::symmatch::FigurePose::randomPose] max_angle must be >= 0, got %f; "
               "returning the rest pose.\n",
               max_angle);
    return pose;
  }
  Random random (seed);
  for (const auto& range : side_joint_ranges)
    for (float& angle : pose.*range.angles)
      angle = drawAngle (angle, range.lower, range.upper, max_angle, random);
  for (const auto& range : central_joint_ranges) {
    float& angle = pose.*range.angle;
    angle = drawAngle (angle, range.lower, range.upper, max_angle, random);
  }
  return pose;
}

SyntheticFigure::SyntheticFigure (const FigureProportions& proportions, std::size_t num_points, std::uint64_t seed)
: proportions_ (proportions)
{
  if (!proportions.isValid ()) {
    PCL_ERROR ("[pcl::symmatch::SyntheticFigure::SyntheticFigure] Invalid proportions: every length must be "
               "finite and positive; the figure is empty.\n");
    return;
  }
  if (num_points == 0 || num_points > static_cast<std::size_t> (std::numeric_limits<int>::max ())) {
    PCL_ERROR ("[pcl::symmatch::SyntheticFigure::SyntheticFigure] The number of points must be in [1, %d], got "
               "%zu; the figure is empty.\n",
               std::numeric_limits<int>::max (), num_points);
    return;
  }

  Random random (seed);
  // Generated in pair order first (left sample, mirror image) and shuffled afterwards.
  Eigen::MatrixX3f points (num_points, 3);
  std::vector<FigurePart> labels (num_points);
  std::vector<int> partners (num_points);
  const auto counts = allocateSamples (num_points / 2, proportions);
  int next = 0;
  for (std::size_t k = 0; k < sampled_parts.size (); ++k) {
    const FigurePart part = sampled_parts[k];
    for (std::size_t s = 0; s < counts[k]; ++s, next += 2) {
      const Eigen::Vector3f point = sampleLocal (part, proportions, random).cast<float> ();
      points.row (next) = point.transpose ();
      points.row (next + 1) << -point.x (), point.y (), point.z ();
      labels[next] = part;
      labels[next + 1] = getMirrorPart (part);
      partners[next] = next + 1;
      partners[next + 1] = next;
    }
  }
  if (num_points % 2 == 1) {
    points.row (next) << 0.0f, proportions.head_offset + proportions.head_radius, 0.0f;
    labels[next] = FigurePart::Head;
    partners[next] = next;
  }

  // Not std::shuffle: its algorithm differs between standard libraries.
  const int count = static_cast<int> (num_points);
  const std::vector<int> order = random.sampleWithoutReplacement (count, count);
  std::vector<int> new_index (num_points);
  for (std::size_t i = 0; i < num_points; ++i)
    new_index[order[i]] = static_cast<int> (i);

  local_points_.resize (num_points, 3);
  labels_.resize (num_points);
  symmetry_.resize (num_points);
  for (std::size_t i = 0; i < num_points; ++i) {
    local_points_.row (i) = points.row (order[i]);
    labels_[i] = labels[order[i]];
    symmetry_[i] = new_index[partners[order[i]]];
  }
}

std::array<Eigen::Isometry3f, num_figure_parts>
SyntheticFigure::computePartTransforms (const FigurePose& pose) const
{
  const FigureProportions& p = proportions_;
  const Eigen::Vector3f unit_x = Eigen::Vector3f::UnitX ();
  std::array<Eigen::Isometry3f, num_figure_parts> transforms;
  auto at = [&transforms] (FigurePart part) -> Eigen::Isometry3f& {
    return transforms[static_cast<std::size_t> (part)];
  };

  Eigen::Isometry3f pelvis = Eigen::Isometry3f::Identity ();
  pelvis.translate (Eigen::Vector3f (0.0f, p.shin_radius + p.shin_length + p.thigh_length, 0.0f));
  const Eigen::Isometry3f torso = pelvis * Eigen::AngleAxisf (pose.torso_bend, unit_x);
  at (FigurePart::Torso) = torso;
  at (FigurePart::Head) = torso * Eigen::Translation3f (0.0f, p.neck_height, 0.0f) *
                          Eigen::AngleAxisf (pose.neck_rotation, Eigen::Vector3f::UnitY ()) *
                          Eigen::AngleAxisf (pose.neck_flexion, unit_x);

  constexpr std::array<std::array<FigurePart, 4>, 2> side_parts{{
      {{FigurePart::LeftUpperArm, FigurePart::LeftForearm, FigurePart::LeftThigh, FigurePart::LeftShin}},
      {{FigurePart::RightUpperArm, FigurePart::RightForearm, FigurePart::RightThigh, FigurePart::RightShin}},
  }};
  for (std::size_t side = 0; side < 2; ++side) {
    // Mirroring a rotation about x leaves it unchanged and negates one about z, so only the
    // sideways angles and offsets change sign on the right.
    const float sign = side == 0 ? 1.0f : -1.0f;
    const auto& parts = side_parts[side];
    const Eigen::Isometry3f upper_arm =
        torso * Eigen::Translation3f (sign * p.shoulder_half_width, p.shoulder_height, 0.0f) *
        Eigen::AngleAxisf (-pose.shoulder_flexion[side], unit_x) *
        Eigen::AngleAxisf (sign * pose.shoulder_abduction[side], Eigen::Vector3f::UnitZ ());
    at (parts[0]) = upper_arm;
    at (parts[1]) = upper_arm * Eigen::Translation3f (0.0f, -p.upper_arm_length, 0.0f) *
                    Eigen::AngleAxisf (-pose.elbow_flexion[side], unit_x);
    const Eigen::Isometry3f thigh = pelvis * Eigen::Translation3f (sign * p.hip_half_width, 0.0f, 0.0f) *
                                    Eigen::AngleAxisf (-pose.hip_flexion[side], unit_x) *
                                    Eigen::AngleAxisf (sign * pose.hip_abduction[side], Eigen::Vector3f::UnitZ ());
    at (parts[2]) = thigh;
    at (parts[3]) = thigh * Eigen::Translation3f (0.0f, -p.thigh_length, 0.0f) *
                    Eigen::AngleAxisf (pose.knee_flexion[side], unit_x);
  }
  return transforms;
}

Eigen::MatrixX3f
SyntheticFigure::computePoints (const FigurePose& pose) const
{
  const auto transforms = computePartTransforms (pose);
  Eigen::MatrixX3f points (size (), 3);
  for (std::size_t i = 0; i < size (); ++i) {
    const Eigen::Vector3f local = local_points_.row (i).transpose ();
    points.row (i) = (transforms[static_cast<std::size_t> (labels_[i])] * local).transpose ();
  }
  return points;
}

void
SyntheticFigure::computeCloud (const FigurePose& pose, pcl::PointCloud<pcl::PointXYZ>& cloud) const
{
  const Eigen::MatrixX3f points = computePoints (pose);
  // resize(count) alone would keep an organized layout of the same count.
  cloud.resize (static_cast<pcl::uindex_t> (size ()), 1);
  cloud.is_dense = points.allFinite ();
  for (std::size_t i = 0; i < size (); ++i)
    cloud[i].getVector3fMap () = points.row (i).transpose ();
}

}  // namespace symmatch
}  // namespace pcl
