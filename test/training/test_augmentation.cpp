#include <pcl/symmatch/training/augmentation.h>

#include "common/random.h"
#include "support/test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <set>
#include <thread>

using namespace pcl::symmatch;

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud
sphere (int levels)
{
  Cloud cloud;
  test::Triangles triangles;
  test::icosphere (levels, cloud, triangles);
  return cloud;
}

/** A box 1 wide, 2 tall and 0.5 deep filled with a regular grid. */
Cloud
box ()
{
  Cloud cloud;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 10; ++k)
        cloud.push_back (pcl::PointXYZ (i / 19.0f, 3 + 2 * j / 39.0f, 0.5f * k / 9.0f));
  return cloud;
}

Eigen::Vector3d
centroidOf (const Cloud& cloud)
{
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero ();
  for (const auto& point : cloud)
    centroid += point.getVector3fMap ().cast<double> ();
  return centroid / double (cloud.size ());
}

double
minimumDistance (const Cloud& cloud, const std::vector<int>& indices)
{
  double best = std::numeric_limits<double>::max ();
  for (std::size_t a = 0; a < indices.size (); ++a)
    for (std::size_t b = a + 1; b < indices.size (); ++b)
      best =
          std::min (best, double ((cloud[indices[a]].getVector3fMap () - cloud[indices[b]].getVector3fMap ()).norm ()));
  return best;
}

TEST (Augmentation, SubsamplingNames)
{
  for (const Subsampling s : {Subsampling::RANDOM, Subsampling::FARTHEST_POINT}) {
    Subsampling parsed = s == Subsampling::RANDOM ? Subsampling::FARTHEST_POINT : Subsampling::RANDOM;
    ASSERT_TRUE (parseSubsampling (subsamplingName (s), parsed));
    EXPECT_EQ (parsed, s);
  }
  EXPECT_STREQ (subsamplingName (Subsampling::RANDOM), "random");
  EXPECT_STREQ (subsamplingName (Subsampling::FARTHEST_POINT), "farthest");
  Subsampling out = Subsampling::FARTHEST_POINT;
  EXPECT_FALSE (parseSubsampling ("fps", out));
  EXPECT_EQ (out, Subsampling::FARTHEST_POINT);
}

TEST (Augmentation, MirrorTruthNames)
{
  for (const MirrorTruth t : {MirrorTruth::SYMMETRY, MirrorTruth::NEAREST}) {
    MirrorTruth parsed = t == MirrorTruth::SYMMETRY ? MirrorTruth::NEAREST : MirrorTruth::SYMMETRY;
    ASSERT_TRUE (parseMirrorTruth (mirrorTruthName (t), parsed));
    EXPECT_EQ (parsed, t);
  }
  EXPECT_STREQ (mirrorTruthName (MirrorTruth::NEAREST), "nearest");
  MirrorTruth out = MirrorTruth::NEAREST;
  EXPECT_FALSE (parseMirrorTruth ("geometry", out));
  EXPECT_EQ (out, MirrorTruth::NEAREST);
}

TEST (Augmentation, CheckRefusesOutOfRangeStrengths)
{
  std::string error;
  EXPECT_TRUE (checkAugmentation (AugmentationOptions (), error));
  const double nan = std::numeric_limits<double>::quiet_NaN (), inf = std::numeric_limits<double>::infinity ();
  const auto expect_refused = [&error] (double AugmentationOptions::*strength, std::initializer_list<double> values) {
    for (const double value : values) {
      AugmentationOptions options;
      options.*strength = value;
      error.clear ();
      EXPECT_FALSE (checkAugmentation (options, error)) << value;
      EXPECT_FALSE (error.empty ());
    }
  };
  expect_refused (&AugmentationOptions::noise, {-0.1, nan, inf});
  expect_refused (&AugmentationOptions::outliers, {-0.1, 1.0, nan});
  expect_refused (&AugmentationOptions::scale, {-0.1, nan, inf});
  expect_refused (&AugmentationOptions::rotation, {-0.1, nan, inf});
  expect_refused (&AugmentationOptions::mirror, {-0.1, 1.5, nan});
  expect_refused (&AugmentationOptions::partial, {-0.1, 1.5, nan});
  AugmentationOptions fine;
  fine.noise = 0.0059;
  fine.outliers = 0.999;
  fine.scale = 0.2;
  fine.rotation = 3.2;
  fine.mirror = 1;
  fine.partial = 1;
  EXPECT_TRUE (checkAugmentation (fine, error)) << error;
}

TEST (Augmentation, SubsampleGivesDistinctSeededIndices)
{
  const Cloud cloud = sphere (3);  // 642 points
  const int n = int (cloud.size ());
  for (const Subsampling method : {Subsampling::RANDOM, Subsampling::FARTHEST_POINT}) {
    Random a (11), b (11), c (12);
    const std::vector<int> first = subsample (cloud, 200, method, a);
    ASSERT_EQ (first.size (), 200u) << subsamplingName (method);
    EXPECT_EQ (std::set<int> (first.begin (), first.end ()).size (), 200u);
    EXPECT_GE (*std::min_element (first.begin (), first.end ()), 0);
    EXPECT_LT (*std::max_element (first.begin (), first.end ()), n);
    EXPECT_EQ (subsample (cloud, 200, method, b), first);
    EXPECT_NE (subsample (cloud, 200, method, c), first);
    // The generator moves on: the next sample differs from the first.
    EXPECT_NE (subsample (cloud, 200, method, a), first);
  }
}

TEST (Augmentation, SubsamplesDoNotDependOnOtherThreadsDrawingFromStdRand)
{
  // pcl::RandomSample's std::rand made the ranks of a threaded data-parallel run disturb each
  // other's samples.
  const Cloud cloud = sphere (3);
  for (const Subsampling method : {Subsampling::RANDOM, Subsampling::FARTHEST_POINT}) {
    Random serial_random (5);
    std::vector<std::vector<int>> serial;
    for (int i = 0; i < 200; ++i)
      serial.push_back (subsample (cloud, 300, method, serial_random));
    std::atomic<bool> done (false);
    std::thread other ([&done] {
      while (!done)
        std::rand ();
    });
    Random random (5);
    int differing = 0;
    for (int i = 0; i < 200; ++i)
      differing += subsample (cloud, 300, method, random) != serial[std::size_t (i)];
    done = true;
    other.join ();
    EXPECT_EQ (differing, 0) << subsamplingName (method);
  }
}

TEST (Augmentation, SubsampleEdgeCounts)
{
  const Cloud cloud = sphere (1);
  std::vector<int> all (cloud.size ());
  std::iota (all.begin (), all.end (), 0);
  Random random (1);
  for (const Subsampling method : {Subsampling::RANDOM, Subsampling::FARTHEST_POINT}) {
    EXPECT_EQ (subsample (cloud, int (cloud.size ()), method, random), all);
    EXPECT_EQ (subsample (cloud, int (cloud.size ()) + 5, method, random), all);
    EXPECT_TRUE (subsample (cloud, 0, method, random).empty ());
    EXPECT_TRUE (subsample (cloud, -3, method, random).empty ());
    EXPECT_TRUE (subsample (Cloud (), 10, method, random).empty ());
  }
}

TEST (Augmentation, SubsampleSurvivesNonFinitePoints)
{
  Cloud cloud = sphere (2);
  cloud[7].x = std::numeric_limits<float>::quiet_NaN ();
  cloud[9].z = std::numeric_limits<float>::infinity ();
  Random random (4);
  for (const Subsampling method : {Subsampling::RANDOM, Subsampling::FARTHEST_POINT}) {
    const std::vector<int> indices = subsample (cloud, 50, method, random);
    EXPECT_EQ (indices.size (), 50u);
    EXPECT_EQ (std::set<int> (indices.begin (), indices.end ()).size (), 50u);
  }
}

TEST (Augmentation, FarthestPointSamplingSpreads)
{
  const Cloud cloud = sphere (4);  // 2562 points
  Random random (2);
  const double farthest = minimumDistance (cloud, subsample (cloud, 150, Subsampling::FARTHEST_POINT, random));
  const double uniform = minimumDistance (cloud, subsample (cloud, 150, Subsampling::RANDOM, random));
  // 150 points spread evenly on the unit sphere are ~0.3 apart; random ones come much closer.
  EXPECT_GT (farthest, 0.2);
  EXPECT_GT (farthest, 2 * uniform);
}

TEST (Augmentation, NoiseHasTheAskedDeviation)
{
  const Cloud clean = box ();  // 8000 points, height 2
  Cloud noisy = clean;
  AugmentationOptions options;
  options.noise = 0.01;
  Random random (8);
  augment (noisy, options, random);
  double sum = 0, squares = 0;
  for (std::size_t i = 0; i < clean.size (); ++i)
    for (int axis = 0; axis < 3; ++axis) {
      const double d = double (noisy[i].data[axis]) - double (clean[i].data[axis]);
      sum += d;
      squares += d * d;
    }
  const double count = 3.0 * double (clean.size ());
  EXPECT_NEAR (sum / count, 0.0, 5 * 0.02 / std::sqrt (count));
  EXPECT_NEAR (std::sqrt (squares / count), 0.02, 0.02 * 0.03);
}

TEST (Augmentation, ZeroStrengthsChangeNothingAndDrawNothing)
{
  const Cloud clean = sphere (2);
  Cloud cloud = clean;
  Random random (6), reference (6);
  augment (cloud, AugmentationOptions (), random);
  for (std::size_t i = 0; i < clean.size (); ++i)
    EXPECT_EQ (cloud[i].getVector3fMap (), clean[i].getVector3fMap ());
  EXPECT_EQ (random.next (), reference.next ());
}

TEST (Augmentation, InvalidOptionsLeaveTheCloud)
{
  const Cloud clean = sphere (2);
  Cloud cloud = clean;
  AugmentationOptions options;
  options.noise = 0.1;
  options.outliers = 1.5;
  Random random (6);
  augment (cloud, options, random);
  for (std::size_t i = 0; i < clean.size (); ++i)
    EXPECT_EQ (cloud[i].getVector3fMap (), clean[i].getVector3fMap ());
}

TEST (Augmentation, OutliersReplaceTheFractionInsideTheBox)
{
  const Cloud clean = sphere (3);  // 642 points on the unit sphere
  Eigen::Vector3f low = clean[0].getVector3fMap (), high = low;
  for (const auto& point : clean) {
    low = low.cwiseMin (point.getVector3fMap ());
    high = high.cwiseMax (point.getVector3fMap ());
  }
  for (const double fraction : {0.1, 0.5}) {
    Cloud cloud = clean;
    AugmentationOptions options;
    options.outliers = fraction;
    Random random (9);
    augment (cloud, options, random);
    int changed = 0, off_sphere = 0;
    for (std::size_t i = 0; i < clean.size (); ++i) {
      const Eigen::Vector3f p = cloud[i].getVector3fMap ();
      if (p == clean[i].getVector3fMap ())
        continue;
      ++changed;
      off_sphere += std::abs (p.norm () - 1.0f) > 1e-3f;
      EXPECT_TRUE ((p.array () >= low.array ()).all () && (p.array () <= high.array ()).all ()) << i;
    }
    EXPECT_EQ (changed, int (std::lround (fraction * double (clean.size ()))));
    EXPECT_GT (off_sphere, changed * 9 / 10);  // uniform in the box, not on the surface
  }
}

TEST (Augmentation, RotationTurnsAboutTheVerticalAxisThroughTheCentroid)
{
  Cloud clean = box ();
  const Eigen::Vector3d centroid = centroidOf (clean);
  AugmentationOptions options;
  options.rotation = 0.5;
  Random random (10);
  int positive = 0;
  for (int trial = 0; trial < 20; ++trial) {
    Cloud cloud = clean;
    augment (cloud, options, random);
    // The angle of the box's first corner about the axis, before and after.
    const double before = std::atan2 (clean[0].z - centroid.z (), clean[0].x - centroid.x ());
    const double after = std::atan2 (cloud[0].z - centroid.z (), cloud[0].x - centroid.x ());
    const double angle = std::remainder (before - after, 2 * M_PI);
    EXPECT_LE (std::abs (angle), 0.5 + 1e-5);
    EXPECT_GT (std::abs (angle), 1e-6);
    // Rigid: the opposite corner turned by the same angle.
    const std::size_t last = clean.size () - 1;
    const double last_before = std::atan2 (clean[last].z - centroid.z (), clean[last].x - centroid.x ());
    const double last_after = std::atan2 (cloud[last].z - centroid.z (), cloud[last].x - centroid.x ());
    EXPECT_NEAR (std::remainder (last_before - last_after, 2 * M_PI), angle, 1e-5);
    positive += angle > 0;
    for (std::size_t i = 0; i < clean.size (); ++i) {
      EXPECT_EQ (cloud[i].y, clean[i].y);
      const double r0 = std::hypot (clean[i].x - centroid.x (), clean[i].z - centroid.z ());
      const double r1 = std::hypot (cloud[i].x - centroid.x (), cloud[i].z - centroid.z ());
      ASSERT_NEAR (r1, r0, 1e-5) << i;
    }
  }
  EXPECT_GT (positive, 3);
  EXPECT_LT (positive, 17);
}

TEST (Augmentation, ScalingStretchesEachAxisAboutTheCentroidWithinItsBound)
{
  const Cloud clean = box ();
  const Eigen::Vector3d centroid = centroidOf (clean);
  AugmentationOptions options;
  options.scale = 0.25;
  Random random (13);
  Eigen::Vector3d smallest = Eigen::Vector3d::Constant (10), largest = Eigen::Vector3d::Zero ();
  for (int trial = 0; trial < 40; ++trial) {
    Cloud cloud = clean;
    augment (cloud, options, random);
    // One factor per axis, the same for every point: read it off the first point off-centre.
    Eigen::Vector3d factor;
    for (int axis = 0; axis < 3; ++axis)
      factor[axis] = (cloud[0].data[axis] - centroid[axis]) / (clean[0].data[axis] - centroid[axis]);
    for (std::size_t i = 0; i < clean.size (); ++i)
      for (int axis = 0; axis < 3; ++axis)
        ASSERT_NEAR (cloud[i].data[axis], centroid[axis] + factor[axis] * (clean[i].data[axis] - centroid[axis]), 1e-5)
            << i << " " << axis;
    EXPECT_LE (factor.maxCoeff (), 1.25 + 1e-5);
    EXPECT_GE (factor.minCoeff (), 1 / 1.25 - 1e-5);
    smallest = smallest.cwiseMin (factor);
    largest = largest.cwiseMax (factor);
    EXPECT_GT ((factor.array () - factor[0]).abs ().maxCoeff (), 1e-4);  // anisotropic
  }
  // Log-uniform over the whole range, on every axis.
  EXPECT_LT (smallest.maxCoeff (), 0.85);
  EXPECT_GT (largest.minCoeff (), 1.15);
}

}  // namespace
