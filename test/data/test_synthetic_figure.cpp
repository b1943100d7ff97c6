#include <pcl/symmatch/data/synthetic_figure.h>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

using pcl::symmatch::FigurePart;
using pcl::symmatch::FigurePose;
using pcl::symmatch::FigureProportions;
using pcl::symmatch::getMirrorPart;
using pcl::symmatch::num_figure_parts;
using pcl::symmatch::SyntheticFigure;

namespace {

constexpr std::size_t num_points = 4001;
constexpr std::uint64_t seed = 42;

std::size_t
partIndex (FigurePart part)
{
  return static_cast<std::size_t> (part);
}

Eigen::Vector3f
flipX (const Eigen::Vector3f& point)
{
  return {-point.x (), point.y (), point.z ()};
}

/** \brief Distance of each point's partner from the point's mirror image. */
std::vector<float>
mirrorErrors (const Eigen::MatrixX3f& points, const std::vector<int>& symmetry)
{
  std::vector<float> errors (symmetry.size ());
  for (std::size_t i = 0; i < symmetry.size (); ++i) {
    const Eigen::Vector3f point = points.row (i).transpose ();
    const Eigen::Vector3f partner = points.row (symmetry[i]).transpose ();
    errors[i] = (partner - flipX (point)).norm ();
  }
  return errors;
}

float
maxOf (const std::vector<float>& values)
{
  float result = 0.0f;
  for (float value : values)
    result = std::max (result, value);
  return result;
}

float
meanOf (const std::vector<float>& values)
{
  double sum = 0.0;
  for (float value : values)
    sum += value;
  return static_cast<float> (sum / static_cast<double> (values.size ()));
}

std::vector<float>
allAngles (const FigurePose& pose)
{
  std::vector<float> angles;
  for (const auto* side : {&pose.shoulder_abduction, &pose.shoulder_flexion, &pose.elbow_flexion, &pose.hip_abduction,
                           &pose.hip_flexion, &pose.knee_flexion})
    angles.insert (angles.end (), side->begin (), side->end ());
  angles.insert (angles.end (), {pose.neck_flexion, pose.neck_rotation, pose.torso_bend});
  return angles;
}

bool
isCapsule (FigurePart part)
{
  return part != FigurePart::Torso && part != FigurePart::Head;
}

/** \brief Axis length and radius of the capsule of a limb part. */
std::pair<float, float>
capsuleOf (FigurePart part, const FigureProportions& p)
{
  switch (part) {
  case FigurePart::LeftUpperArm:
  case FigurePart::RightUpperArm:
    return {p.upper_arm_length, p.upper_arm_radius};
  case FigurePart::LeftForearm:
  case FigurePart::RightForearm:
    return {p.forearm_length, p.forearm_radius};
  case FigurePart::LeftThigh:
  case FigurePart::RightThigh:
    return {p.thigh_length, p.thigh_radius};
  default:
    return {p.shin_length, p.shin_radius};
  }
}

/** \brief Centre and semi-axes of the ellipsoid of the torso or head, in its local frame. */
std::pair<Eigen::Vector3f, Eigen::Vector3f>
ellipsoidOf (FigurePart part, const FigureProportions& p)
{
  if (part == FigurePart::Torso)
    return {Eigen::Vector3f (0.0f, p.torso_center_height, 0.0f),
            Eigen::Vector3f (p.torso_half_width, p.torso_half_height, p.torso_half_depth)};
  return {Eigen::Vector3f (0.0f, p.head_offset, 0.0f), Eigen::Vector3f::Constant (p.head_radius)};
}

/** \brief Ellipsoid area by midpoint integration of the parametric surface element. */
double
integrateEllipsoidArea (const Eigen::Vector3d& r)
{
  const int steps = 400;
  const double pi = 3.14159265358979323846;
  const double dt = pi / steps;
  const double dp = 2.0 * pi / (2 * steps);
  double area = 0.0;
  for (int i = 0; i < steps; ++i) {
    const double t = (i + 0.5) * dt;
    for (int j = 0; j < 2 * steps; ++j) {
      const double f = (j + 0.5) * dp;
      const Eigen::Vector3d d_t (r.x () * std::cos (t) * std::cos (f), -r.y () * std::sin (t),
                                 r.z () * std::cos (t) * std::sin (f));
      const Eigen::Vector3d d_f (-r.x () * std::sin (t) * std::sin (f), 0.0, r.z () * std::sin (t) * std::cos (f));
      area += d_t.cross (d_f).norm () * dt * dp;
    }
  }
  return area;
}

/** \brief Area of a full part, computed independently of the library. */
double
partArea (FigurePart part, const FigureProportions& p)
{
  const double pi = 3.14159265358979323846;
  if (isCapsule (part)) {
    const auto [length, radius] = capsuleOf (part, p);
    return 2.0 * pi * radius * length + 4.0 * pi * radius * radius;
  }
  return integrateEllipsoidArea (ellipsoidOf (part, p).second.cast<double> ());
}

/** \brief Points in the local frames of their parts, recovered through the part transforms. */
Eigen::MatrixX3f
localPoints (const SyntheticFigure& figure, const FigurePose& pose)
{
  const Eigen::MatrixX3f points = figure.computePoints (pose);
  const auto transforms = figure.computePartTransforms (pose);
  Eigen::MatrixX3f local (points.rows (), 3);
  for (Eigen::Index i = 0; i < points.rows (); ++i) {
    const Eigen::Vector3f point = points.row (i).transpose ();
    const auto part = figure.getPartLabels ()[i];
    local.row (i) = (transforms[partIndex (part)].inverse () * point).transpose ();
  }
  return local;
}

}  // namespace

TEST (SyntheticFigure, ExactPointCountForOddAndEvenSizes)
{
  for (std::size_t n : {1u, 2u, 3u, 1000u, 4001u}) {
    const SyntheticFigure figure (FigureProportions (), n, seed);
    EXPECT_TRUE (figure.isValid ());
    EXPECT_EQ (figure.size (), n);
    EXPECT_EQ (figure.getSymmetry ().size (), n);
    EXPECT_EQ (figure.getPartLabels ().size (), n);
    EXPECT_EQ (static_cast<std::size_t> (figure.computePoints (FigurePose ()).rows ()), n);
  }
}

TEST (SyntheticFigure, DeterministicForASeedDifferentForAnother)
{
  const SyntheticFigure a (FigureProportions (), num_points, seed);
  const SyntheticFigure b (FigureProportions (), num_points, seed);
  const SyntheticFigure c (FigureProportions (), num_points, seed + 1);
  const FigurePose pose = FigurePose::randomPose (7);
  EXPECT_EQ (a.computePoints (pose), b.computePoints (pose));
  EXPECT_EQ (a.getSymmetry (), b.getSymmetry ());
  EXPECT_EQ (a.getPartLabels (), b.getPartLabels ());
  EXPECT_GT ((a.computePoints (pose) - c.computePoints (pose)).cwiseAbs ().maxCoeff (), 0.01f);
  EXPECT_NE (a.getSymmetry (), c.getSymmetry ());
}

TEST (SyntheticFigure, CloudMatchesPoints)
{
  const SyntheticFigure figure (FigureProportions (), num_points, seed);
  const FigurePose pose = FigurePose::randomPose (3);
  const Eigen::MatrixX3f points = figure.computePoints (pose);
  // Start from an organized cloud of the same size: the result must still be unorganized.
  pcl::PointCloud<pcl::PointXYZ> cloud (1, static_cast<pcl::uindex_t> (num_points));
  figure.computeCloud (pose, cloud);
  ASSERT_EQ (cloud.size (), num_points);
  EXPECT_EQ (cloud.width, num_points);
  EXPECT_EQ (cloud.height, 1u);
  EXPECT_TRUE (cloud.is_dense);
  for (std::size_t i = 0; i < num_points; ++i)
    EXPECT_EQ (cloud[i].getVector3fMap (), points.row (i).transpose ());
}

TEST (SyntheticFigure, SymmetryIsAnInvolutionBetweenMirrorParts)
{
  for (std::size_t n : {1000u, 4001u}) {
    const SyntheticFigure figure (FigureProportions (), n, seed);
    const auto& symmetry = figure.getSymmetry ();
    const auto& labels = figure.getPartLabels ();
    const Eigen::MatrixX3f rest = figure.computePoints (FigurePose ());
    std::size_t fixed_points = 0;
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_GE (symmetry[i], 0);
      ASSERT_LT (static_cast<std::size_t> (symmetry[i]), n);
      EXPECT_EQ (static_cast<std::size_t> (symmetry[symmetry[i]]), i);
      EXPECT_EQ (labels[symmetry[i]], getMirrorPart (labels[i]));
      if (static_cast<std::size_t> (symmetry[i]) == i) {
        ++fixed_points;
        EXPECT_EQ (rest (i, 0), 0.0f);
      }
    }
    EXPECT_EQ (fixed_points, n % 2);
  }
}

TEST (SyntheticFigure, RestPoseIsMirrorSymmetric)
{
  const SyntheticFigure figure (FigureProportions (), num_points, seed);
  const auto errors = mirrorErrors (figure.computePoints (FigurePose ()), figure.getSymmetry ());
  EXPECT_LT (maxOf (errors), 1e-5f);
}

TEST (SyntheticFigure, PoseWithEqualSidesIsMirrorSymmetric)
{
  const SyntheticFigure figure (FigureProportions (), num_points, seed);
  for (std::uint64_t pose_seed : {1u, 2u, 3u}) {
    FigurePose pose = FigurePose::randomPose (pose_seed);
    for (auto* side : {&pose.shoulder_abduction, &pose.shoulder_flexion, &pose.elbow_flexion, &pose.hip_abduction,
                       &pose.hip_flexion, &pose.knee_flexion})
      (*side)[1] = (*side)[0];
    pose.neck_rotation = 0.0f;
    const auto errors = mirrorErrors (figure.computePoints (pose), figure.getSymmetry ());
    EXPECT_LT (maxOf (errors), 1e-5f) << "pose seed " << pose_seed;
  }
}

TEST (SyntheticFigure, MirroredPoseGivesMirrorImage)
{
  const SyntheticFigure figure (FigureProportions (), num_points, seed);
  const FigurePose pose = FigurePose::randomPose (5);
  const Eigen::MatrixX3f points = figure.computePoints (pose);
  const Eigen::MatrixX3f mirrored = figure.computePoints (pose.mirrored ());
  const auto& symmetry = figure.getSymmetry ();
  float max_error = 0.0f;
  for (std::size_t i = 0; i < num_points; ++i) {
    const Eigen::Vector3f expected = flipX (points.row (i).transpose ());
    const Eigen::Vector3f actual = mirrored.row (symmetry[i]).transpose ();
    max_error = std::max (max_error, (actual - expected).norm ());
  }
  EXPECT_LT (max_error, 1e-5f);
}

TEST (SyntheticFigure, RandomPoseIsNotMirrorSymmetric)
{
  const SyntheticFigure figure (FigureProportions (), num_points, seed);
  const float height = figure.getProportions ().getHeight ();
  for (std::uint64_t pose_seed : {1u, 2u, 3u, 4u}) {
    const auto errors = mirrorErrors (figure.computePoints (FigurePose::randomPose (pose_seed)), figure.getSymmetry ());
    EXPECT_GT (meanOf (errors), 0.02f * height) << "pose seed " << pose_seed;
  }
}

TEST (SyntheticFigure, RandomPosesAreNotRigidlyRelated)
{
  const SyntheticFigure figure (FigureProportions (), num_points, seed);
  const float height = figure.getProportions ().getHeight ();
  for (std::uint64_t pose_seed : {1u, 3u, 5u}) {
    // In double: GCC 12 reports a spurious -Warray-bounds inside umeyama for float.
    const Eigen::Matrix3Xd a = figure.computePoints (FigurePose::randomPose (pose_seed)).transpose ().cast<double> ();
    const Eigen::Matrix3Xd b =
        figure.computePoints (FigurePose::randomPose (pose_seed + 1)).transpose ().cast<double> ();
    const Eigen::Matrix4d alignment = Eigen::umeyama (a, b, false);
    const Eigen::Matrix3Xd aligned =
        (alignment.topLeftCorner<3, 3> () * a).colwise () + alignment.topRightCorner<3, 1> ();
    const double rms = std::sqrt ((aligned - b).colwise ().squaredNorm ().mean ());
    EXPECT_GT (rms, 0.05 * height) << "pose seeds " << pose_seed << ", " << pose_seed + 1;
  }
}

TEST (SyntheticFigure, PartsAreRigidAboutTheirJoints)
{
  const SyntheticFigure figure (FigureProportions (), num_points, seed);
  const auto& labels = figure.getPartLabels ();
  const FigurePose rest;
  const Eigen::MatrixX3f rest_points = figure.computePoints (rest);
  const auto rest_joints = figure.computePartTransforms (rest);
  for (std::uint64_t pose_seed : {1u, 2u}) {
    const FigurePose pose = FigurePose::randomPose (pose_seed, std::numeric_limits<float>::infinity ());
    const Eigen::MatrixX3f points = figure.computePoints (pose);
    const auto joints = figure.computePartTransforms (pose);
    float max_change = 0.0f;
    for (std::size_t i = 0; i < num_points; ++i) {
      const std::size_t part = partIndex (labels[i]);
      const float before = (rest_points.row (i).transpose () - rest_joints[part].translation ()).norm ();
      const float after = (points.row (i).transpose () - joints[part].translation ()).norm ();
      max_change = std::max (max_change, std::abs (after - before));
    }
    EXPECT_LT (max_change, 1e-5f);
  }
}

TEST (SyntheticFigure, DistalSegmentsFollowTheirParents)
{
  const SyntheticFigure figure (FigureProportions (), num_points, seed);
  const FigureProportions& p = figure.getProportions ();
  const FigurePose pose = FigurePose::randomPose (9);
  const auto transforms = figure.computePartTransforms (pose);
  // Each distal joint sits at the end of its parent segment's axis.
  for (auto [parent, child, length] :
       {std::make_tuple (FigurePart::LeftUpperArm, FigurePart::LeftForearm, p.upper_arm_length),
        std::make_tuple (FigurePart::RightUpperArm, FigurePart::RightForearm, p.upper_arm_length),
        std::make_tuple (FigurePart::LeftThigh, FigurePart::LeftShin, p.thigh_length),
        std::make_tuple (FigurePart::RightThigh, FigurePart::RightShin, p.thigh_length)}) {
    const Eigen::Vector3f end = transforms[partIndex (parent)] * Eigen::Vector3f (0, -length, 0);
    EXPECT_LT ((end - transforms[partIndex (child)].translation ()).norm (), 1e-5f);
  }

  // Moving the left shoulder moves the whole left arm and nothing else.
  FigurePose raised = pose;
  raised.shoulder_flexion[0] += 0.5f;
  const Eigen::MatrixX3f before = figure.computePoints (pose);
  const Eigen::MatrixX3f after = figure.computePoints (raised);
  const auto& labels = figure.getPartLabels ();
  for (std::size_t i = 0; i < num_points; ++i) {
    const float moved = (after.row (i) - before.row (i)).norm ();
    // Upper-arm points near the shoulder barely move, so only the forearm is checked for motion.
    if (labels[i] == FigurePart::LeftForearm) {
      EXPECT_GT (moved, 0.01f);
    }
    else if (labels[i] != FigurePart::LeftUpperArm) {
      EXPECT_EQ (moved, 0.0f);
    }
  }
}

TEST (SyntheticFigure, RestHeightMatchesProportions)
{
  const SyntheticFigure figure (FigureProportions (), num_points, seed);
  const float height = figure.getProportions ().getHeight ();
  EXPECT_NEAR (height, 1.0f, 0.05f);
  const Eigen::MatrixX3f rest = figure.computePoints (FigurePose ());
  const float bottom = rest.col (1).minCoeff ();
  const float top = rest.col (1).maxCoeff ();
  EXPECT_NEAR (top - bottom, height, 0.1f * height);
  EXPECT_NEAR (bottom, 0.0f, 0.01f * height);
}

TEST (SyntheticFigure, PointsLieOnTheirPartSurfaces)
{
  const SyntheticFigure figure (FigureProportions (), num_points, seed);
  const FigureProportions& p = figure.getProportions ();
  const Eigen::MatrixX3f local = localPoints (figure, FigurePose::randomPose (11));
  for (std::size_t i = 0; i < num_points; ++i) {
    const FigurePart part = figure.getPartLabels ()[i];
    const Eigen::Vector3f point = local.row (i).transpose ();
    if (isCapsule (part)) {
      const auto [length, radius] = capsuleOf (part, p);
      const Eigen::Vector3f on_axis (0.0f, std::clamp (point.y (), -length, 0.0f), 0.0f);
      EXPECT_NEAR ((point - on_axis).norm (), radius, 1e-5f);
    }
    else {
      const auto [center, radii] = ellipsoidOf (part, p);
      EXPECT_NEAR ((point - center).cwiseQuotient (radii).norm (), 1.0f, 1e-5f);
    }
  }
}

TEST (SyntheticFigure, PartSharesFollowArea)
{
  const std::size_t n = 20000;
  const SyntheticFigure figure (FigureProportions (), n, seed);
  std::array<std::size_t, num_figure_parts> counts{};
  for (FigurePart part : figure.getPartLabels ())
    ++counts[partIndex (part)];
  std::array<double, num_figure_parts> areas;
  for (std::size_t k = 0; k < num_figure_parts; ++k)
    areas[k] = partArea (static_cast<FigurePart> (k), figure.getProportions ());
  double total_area = 0.0;
  for (double area : areas)
    total_area += area;
  for (std::size_t k = 0; k < num_figure_parts; ++k) {
    const double share = static_cast<double> (counts[k]) / n;
    const double expected = areas[k] / total_area;
    EXPECT_NEAR (share, expected, 0.02 * expected) << "part " << k;
  }
}

TEST (SyntheticFigure, PointsCoverEachPart)
{
  const std::size_t n = 20000;
  const SyntheticFigure figure (FigureProportions (), n, seed);
  const FigureProportions& p = figure.getProportions ();
  const Eigen::MatrixX3f local = localPoints (figure, FigurePose::randomPose (13));
  const auto& labels = figure.getPartLabels ();
  for (std::size_t k = 0; k < num_figure_parts; ++k) {
    const FigurePart part = static_cast<FigurePart> (k);
    // Expected local bounding box, and a centre to count the points' octants around.
    Eigen::Vector3f low, high, center;
    if (isCapsule (part)) {
      const auto [length, radius] = capsuleOf (part, p);
      low = Eigen::Vector3f (-radius, -length - radius, -radius);
      high = Eigen::Vector3f (radius, radius, radius);
      center = Eigen::Vector3f (0.0f, -0.5f * length, 0.0f);
    }
    else {
      const auto [ellipsoid_center, radii] = ellipsoidOf (part, p);
      low = ellipsoid_center - radii;
      high = ellipsoid_center + radii;
      center = ellipsoid_center;
    }
    Eigen::Vector3f seen_low = Eigen::Vector3f::Constant (std::numeric_limits<float>::max ());
    Eigen::Vector3f seen_high = -seen_low;
    std::array<std::size_t, 8> octants{};
    std::size_t count = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (labels[i] != part)
        continue;
      const Eigen::Vector3f point = local.row (i).transpose ();
      seen_low = seen_low.cwiseMin (point);
      seen_high = seen_high.cwiseMax (point);
      const Eigen::Vector3f offset = point - center;
      ++octants[(offset.x () > 0) + 2 * (offset.y () > 0) + 4 * (offset.z () > 0)];
      ++count;
    }
    const float tolerance = 0.03f * (high - low).maxCoeff ();
    EXPECT_LT ((seen_low - low).cwiseAbs ().maxCoeff (), tolerance) << "part " << k;
    EXPECT_LT ((seen_high - high).cwiseAbs ().maxCoeff (), tolerance) << "part " << k;
    // Each part is symmetric about its centre's three axis planes, so its octants have equal area.
    for (std::size_t octant : octants)
      EXPECT_NEAR (static_cast<double> (octant), count / 8.0, 0.2 * count / 8.0) << "part " << k;
  }
}

TEST (SyntheticFigure, RestPoseLimbsClearTheTorso)
{
  const SyntheticFigure figure (FigureProportions (), num_points, seed);
  const FigureProportions& p = figure.getProportions ();
  const Eigen::MatrixX3f rest = figure.computePoints (FigurePose ());
  const auto torso = figure.computePartTransforms (FigurePose ())[partIndex (FigurePart::Torso)];
  const auto [center, radii] = ellipsoidOf (FigurePart::Torso, p);
  for (std::size_t i = 0; i < num_points; ++i) {
    const FigurePart part = figure.getPartLabels ()[i];
    const Eigen::Vector3f point = rest.row (i).transpose ();
    if (part == FigurePart::LeftForearm || part == FigurePart::RightForearm || part == FigurePart::LeftShin ||
        part == FigurePart::RightShin) {
      const Eigen::Vector3f in_torso = torso.inverse () * point - center;
      EXPECT_GT (in_torso.cwiseQuotient (radii).norm (), 1.1f);
    }
    // The legs do not touch each other.
    if (part == FigurePart::LeftThigh || part == FigurePart::LeftShin) {
      EXPECT_GT (point.x (), 0.0f);
    }
    if (part == FigurePart::RightThigh || part == FigurePart::RightShin) {
      EXPECT_LT (point.x (), 0.0f);
    }
  }
}

TEST (FigurePose, RandomPoseIsDeterministicAndWithinMaxAngle)
{
  const auto rest = allAngles (FigurePose ());
  EXPECT_EQ (allAngles (FigurePose::randomPose (1)), allAngles (FigurePose::randomPose (1)));
  EXPECT_NE (allAngles (FigurePose::randomPose (1)), allAngles (FigurePose::randomPose (2)));
  EXPECT_EQ (allAngles (FigurePose::randomPose (1, 0.0f)), rest);
  for (std::uint64_t pose_seed = 0; pose_seed < 20; ++pose_seed) {
    const FigurePose pose = FigurePose::randomPose (pose_seed, 0.5f);
    const auto angles = allAngles (pose);
    for (std::size_t k = 0; k < angles.size (); ++k)
      EXPECT_LE (std::abs (angles[k] - rest[k]), 0.5f + 1e-6f);
    EXPECT_NE (pose.elbow_flexion[0], pose.elbow_flexion[1]);
    EXPECT_NE (pose.hip_flexion[0], pose.hip_flexion[1]);
  }
  // Elbows and knees only bend one way.
  const FigurePose wild = FigurePose::randomPose (3, std::numeric_limits<float>::infinity ());
  for (const auto& side : {wild.elbow_flexion, wild.knee_flexion})
    for (float angle : side)
      EXPECT_GE (angle, 0.0f);
}

TEST (FigurePose, InvalidMaxAngleGivesRestPose)
{
  const auto rest = allAngles (FigurePose ());
  EXPECT_EQ (allAngles (FigurePose::randomPose (1, -0.1f)), rest);
  EXPECT_EQ (allAngles (FigurePose::randomPose (1, std::numeric_limits<float>::quiet_NaN ())), rest);
}

TEST (SyntheticFigure, InvalidInputGivesEmptyFigure)
{
  EXPECT_TRUE (FigureProportions ().isValid ());
  std::vector<FigureProportions> invalid (4);
  invalid[0].head_radius = -0.1f;
  invalid[1].thigh_length = std::numeric_limits<float>::quiet_NaN ();
  invalid[2].torso_half_depth = 0.0f;
  invalid[3].forearm_radius = std::numeric_limits<float>::infinity ();
  for (const auto& proportions : invalid)
    EXPECT_FALSE (proportions.isValid ());

  std::vector<SyntheticFigure> figures;
  for (const auto& proportions : invalid)
    figures.emplace_back (proportions, num_points, seed);
  figures.emplace_back (FigureProportions (), 0, seed);
  figures.emplace_back (FigureProportions (), static_cast<std::size_t> (std::numeric_limits<int>::max ()) + 1, seed);
  for (const auto& figure : figures) {
    EXPECT_FALSE (figure.isValid ());
    EXPECT_EQ (figure.size (), 0u);
    EXPECT_TRUE (figure.getSymmetry ().empty ());
    EXPECT_TRUE (figure.getPartLabels ().empty ());
    EXPECT_EQ (figure.computePoints (FigurePose ()).rows (), 0);
    pcl::PointCloud<pcl::PointXYZ> cloud (3, 1);
    figure.computeCloud (FigurePose (), cloud);
    EXPECT_TRUE (cloud.empty ());
  }
}
