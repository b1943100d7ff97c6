#include "common/random.h"
#include <pcl/symmatch/data/surface_sampling.h>

#include "support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace pcl::symmatch;
using test::Cloud;
using test::Triangles;

namespace {

/** \brief count samples of the mesh from a generator of seed; fails the test on an error. */
SurfaceSamples
samplesOf (const Cloud& vertices, const Triangles& triangles, std::size_t count, const SurfaceDensity& density,
           std::uint64_t seed)
{
  Random random (seed);
  SurfaceSamples samples;
  std::string error;
  EXPECT_TRUE (sampleSurface (vertices, triangles, count, density, random, samples, error)) << error;
  return samples;
}

/** \brief How many samples lie in the slab low < p.d <= high. */
std::size_t
inSlab (const SurfaceSamples& samples, const Eigen::Vector3f& d, float low, float high)
{
  std::size_t count = 0;
  for (const pcl::PointXYZ& point : samples.points) {
    const float t = point.getVector3fMap ().dot (d);
    count += t > low && t <= high;
  }
  return count;
}

}  // namespace

TEST (SurfaceSampling, PointsLieOnTheirTrianglesWithTheNearestCorner)
{
  Cloud sphere;
  Triangles triangles;
  test::icosphere (2, sphere, triangles);
  const SurfaceSamples samples = samplesOf (sphere, triangles, 3000, {}, 1);
  ASSERT_EQ (samples.points.size (), 3000u);
  ASSERT_EQ (samples.triangle.size (), 3000u);
  ASSERT_EQ (samples.nearest_vertex.size (), 3000u);
  EXPECT_EQ (samples.direction, Eigen::Vector3f::Zero ());
  for (std::size_t i = 0; i < samples.points.size (); ++i) {
    ASSERT_GE (samples.triangle[i], 0);
    ASSERT_LT (std::size_t (samples.triangle[i]), triangles.size ());
    const Eigen::Vector3i& t = triangles[samples.triangle[i]];
    const Eigen::Vector3d a = sphere[t[0]].getVector3fMap ().cast<double> (),
                          b = sphere[t[1]].getVector3fMap ().cast<double> (),
                          c = sphere[t[2]].getVector3fMap ().cast<double> ();
    const Eigen::Vector3d p = samples.points[i].getVector3fMap ().cast<double> ();
    // Barycentric coordinates of p in its triangle's plane, and its distance to that plane.
    const Eigen::Vector3d normal = (b - a).cross (c - a).normalized ();
    EXPECT_NEAR ((p - a).dot (normal), 0.0, 1e-6) << i;
    Eigen::Matrix<double, 3, 2> edges;
    edges << b - a, c - a;
    const Eigen::Vector2d uv = edges.colPivHouseholderQr ().solve (p - a);
    EXPECT_GE (uv[0], -1e-5) << i;
    EXPECT_GE (uv[1], -1e-5) << i;
    EXPECT_LE (uv[0] + uv[1], 1.0 + 1e-5) << i;
    // The nearest corner is a corner, and none is nearer.
    const int nearest = samples.nearest_vertex[i];
    EXPECT_TRUE (nearest == t[0] || nearest == t[1] || nearest == t[2]) << i;
    for (int k = 0; k < 3; ++k)
      EXPECT_LE ((sphere[nearest].getVector3fMap () - samples.points[i].getVector3fMap ()).squaredNorm (),
                 (sphere[t[k]].getVector3fMap () - samples.points[i].getVector3fMap ()).squaredNorm ())
          << i;
  }
}

TEST (SurfaceSampling, CountsFollowTheAreas)
{
  // Triangles of area 0.5, 1.5 and 0 (a degenerate one, never picked) in the plane z = 0.
  Cloud vertices;
  for (const auto& p : {Eigen::Vector3f (0, 0, 0), Eigen::Vector3f (1, 0, 0), Eigen::Vector3f (0, 1, 0),
                        Eigen::Vector3f (5, 0, 0), Eigen::Vector3f (8, 0, 0), Eigen::Vector3f (5, 1, 0)})
    vertices.push_back ({p.x (), p.y (), p.z ()});
  const Triangles triangles = {{0, 1, 2}, {0, 1, 1}, {3, 4, 5}};
  const std::size_t count = 40000;
  const SurfaceSamples samples = samplesOf (vertices, triangles, count, {}, 2);
  std::size_t per_triangle[3] = {0, 0, 0};
  Eigen::Vector3d mean_small = Eigen::Vector3d::Zero ();
  for (std::size_t i = 0; i < count; ++i) {
    ++per_triangle[samples.triangle[i]];
    if (samples.triangle[i] == 0)
      mean_small += samples.points[i].getVector3fMap ().cast<double> ();
  }
  EXPECT_EQ (per_triangle[1], 0u);
  // A quarter of the area: 10000 expected, binomial standard deviation 87.
  EXPECT_NEAR (double (per_triangle[0]), 0.25 * double (count), 350.0);
  EXPECT_EQ (per_triangle[0] + per_triangle[2], count);
  // Uniform in the triangle: the samples' mean is its centroid (1/3, 1/3).
  mean_small /= double (per_triangle[0]);
  EXPECT_NEAR (mean_small.x (), 1.0 / 3.0, 0.01);
  EXPECT_NEAR (mean_small.y (), 1.0 / 3.0, 0.01);
}

TEST (SurfaceSampling, UnevenDensityIsTenTimesHigherAheadThanBehind)
{
  // On a unit sphere, slabs of equal thickness along d have equal areas (Archimedes), so
  // their counts follow the density alone: exp (b t) with b = ln (10) / (2 r), r ~ 1 here.
  Cloud sphere;
  Triangles triangles;
  test::icosphere (4, sphere, triangles);
  SurfaceDensity uneven;
  uneven.uneven = true;
  const SurfaceSamples samples = samplesOf (sphere, triangles, 100000, uneven, 3);
  const Eigen::Vector3f d = samples.direction;
  EXPECT_NEAR (d.norm (), 1.0f, 1e-6f);
  const double ahead = double (inSlab (samples, d, 0.8f, 1.0f)), behind = double (inSlab (samples, d, -1.0f, -0.8f));
  // The slabs' centres are 1.8 apart: the density ratio between t = +1 and -1 is (ahead / behind)^(2 / 1.8).
  const double ratio = std::pow (ahead / behind, 2.0 / 1.8);
  EXPECT_GT (ratio, 9.0);
  EXPECT_LT (ratio, 11.5);

  // The same slabs of a uniform sample hold as many points each; another seed, another direction.
  const SurfaceSamples uniform = samplesOf (sphere, triangles, 100000, {}, 3);
  EXPECT_NEAR (double (inSlab (uniform, d, 0.8f, 1.0f)) / double (inSlab (uniform, d, -1.0f, -0.8f)), 1.0, 0.1);
  EXPECT_LT (samplesOf (sphere, triangles, 10, uneven, 4).direction.dot (d), 0.999f);
}

TEST (SurfaceSampling, OneSeedOneSample)
{
  Cloud sphere;
  Triangles triangles;
  test::icosphere (1, sphere, triangles);
  SurfaceDensity uneven;
  uneven.uneven = true;
  for (const SurfaceDensity& density : {SurfaceDensity (), uneven}) {
    const SurfaceSamples first = samplesOf (sphere, triangles, 500, density, 11);
    const SurfaceSamples again = samplesOf (sphere, triangles, 500, density, 11);
    const SurfaceSamples other = samplesOf (sphere, triangles, 500, density, 12);
    EXPECT_EQ (first.triangle, again.triangle);
    EXPECT_EQ (first.nearest_vertex, again.nearest_vertex);
    EXPECT_EQ (first.direction, again.direction);
    std::size_t same = 0;
    for (std::size_t i = 0; i < 500; ++i) {
      EXPECT_EQ (first.points[i].getVector3fMap (), again.points[i].getVector3fMap ()) << i;
      same += first.points[i].getVector3fMap () == other.points[i].getVector3fMap ();
    }
    EXPECT_EQ (same, 0u);
  }
}

TEST (SurfaceSampling, RefusesWhatHasNoSurface)
{
  Cloud sphere;
  Triangles triangles;
  test::icosphere (0, sphere, triangles);
  SurfaceSamples kept;
  kept.triangle = {7};
  const auto refused = [&] (const Cloud& vertices, const Triangles& faces, std::size_t count,
                            const SurfaceDensity& density, const std::string& reason) {
    Random random (5);
    std::string error;
    EXPECT_FALSE (sampleSurface (vertices, faces, count, density, random, kept, error)) << reason;
    EXPECT_NE (error.find (reason), std::string::npos) << error;
    EXPECT_EQ (kept.triangle, std::vector<int>{7});
  };
  refused (sphere, triangles, 0, {}, "no samples");
  refused (sphere, {}, 10, {}, "no triangles");
  refused (sphere, {{0, 1, 12}}, 10, {}, "names vertex 12 of 12");
  refused (sphere, {{0, -1, 2}}, 10, {}, "names vertex -1");
  refused (sphere, {{0, 0, 1}, {2, 2, 2}}, 10, {}, "no area");
  Cloud flat (3, 1, pcl::PointXYZ (0.0f, 0.0f, 0.0f));
  refused (flat, {{0, 1, 2}}, 10, {}, "no area");
  Cloud holed = sphere;
  holed[3].x = std::numeric_limits<float>::quiet_NaN ();
  holed.is_dense = false;
  refused (holed, triangles, 10, {}, "not finite (vertex 3)");
  SurfaceDensity inverted;
  inverted.uneven = true;
  inverted.ratio = 0.5;
  refused (sphere, triangles, 10, inverted, "at least 1");
}
