#include "common/random.h"
#include <pcl/symmatch/data/partial_shape.h>

#include "support/test_meshes.h"

#include <gtest/gtest.h>

#include <limits>

using namespace pcl::symmatch;
using test::Cloud;
using test::Triangles;

namespace {

PartialRegion
regionOf (const Cloud& vertices, const Triangles& triangles, PartialKind kind, std::uint64_t seed)
{
  Random random (seed);
  PartialRegion region;
  std::string error;
  EXPECT_TRUE (drawPartialRegion (vertices, triangles, kind, random, region, error)) << error;
  return region;
}

/** \brief An icosphere fine enough that one triangle is a small part of the area. */
void
fineSphere (Cloud& vertices, Triangles& triangles)
{
  test::icosphere (4, vertices, triangles);
}

}  // namespace

TEST (PartialShape, NamesReadBack)
{
  for (PartialKind kind : {PartialKind::NONE, PartialKind::CUTS, PartialKind::TWO_CUTS, PartialKind::HOLES}) {
    PartialKind read = PartialKind::NONE;
    ASSERT_TRUE (parsePartialKind (partialKindName (kind), read)) << partialKindName (kind);
    EXPECT_EQ (read, kind);
  }
  PartialKind kind = PartialKind::HOLES;
  EXPECT_FALSE (parsePartialKind ("slices", kind));
  EXPECT_EQ (kind, PartialKind::HOLES);
}

TEST (PartialShape, NoneKeepsEverything)
{
  Cloud sphere;
  Triangles triangles;
  fineSphere (sphere, triangles);
  const PartialRegion region = regionOf (sphere, triangles, PartialKind::NONE, 1);
  EXPECT_TRUE (region.planes.empty ());
  EXPECT_TRUE (region.holes.empty ());
  EXPECT_DOUBLE_EQ (keptAreaFraction (sphere, triangles, region), 1.0);
}

TEST (PartialShape, CutsKeepHalfToNineTenthsOfTheSurface)
{
  Cloud sphere;
  Triangles triangles;
  fineSphere (sphere, triangles);
  double smallest = 1.0, largest = 0.0;
  for (PartialKind kind : {PartialKind::CUTS, PartialKind::TWO_CUTS})
    for (std::uint64_t seed = 0; seed < 40; ++seed) {
      const PartialRegion region = regionOf (sphere, triangles, kind, seed);
      ASSERT_EQ (region.planes.size (), kind == PartialKind::CUTS ? 1u : 2u);
      EXPECT_TRUE (region.holes.empty ());
      for (const Eigen::Vector4f& plane : region.planes)
        EXPECT_NEAR (plane.head<3> ().norm (), 1.0f, 1e-5f);
      const double kept = keptAreaFraction (sphere, triangles, region);
      // A triangle of the 5120 is about 1/5120 of the area: the cut overshoots by less.
      EXPECT_GE (kept, 0.5) << partialKindName (kind) << " seed " << seed;
      EXPECT_LE (kept, 0.9 + 1e-3) << partialKindName (kind) << " seed " << seed;
      smallest = std::min (smallest, kept);
      largest = std::max (largest, kept);
    }
  // The fractions spread over the range, not one value.
  EXPECT_LT (smallest, 0.6);
  EXPECT_GT (largest, 0.8);
}

TEST (PartialShape, HolesTakeOutATenthToTwoFifthsInThreeToFiveBalls)
{
  Cloud sphere;
  Triangles triangles;
  fineSphere (sphere, triangles);
  std::size_t fewest = 10, most = 0;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const PartialRegion region = regionOf (sphere, triangles, PartialKind::HOLES, seed);
    EXPECT_TRUE (region.planes.empty ());
    fewest = std::min (fewest, region.holes.size ());
    most = std::max (most, region.holes.size ());
    EXPECT_GE (region.holes.size (), 3u);
    EXPECT_LE (region.holes.size (), 5u);
    const double removed = 1.0 - keptAreaFraction (sphere, triangles, region);
    EXPECT_GE (removed, 0.1) << "seed " << seed;
    EXPECT_LE (removed, 0.4 + 1e-3) << "seed " << seed;
    // Each ball is centred on the surface of the unit sphere.
    for (const Eigen::Vector4f& hole : region.holes) {
      EXPECT_NEAR (hole.head<3> ().norm (), 1.0f, 0.01f);
      EXPECT_GT (hole[3], 0.0f);
    }
  }
  EXPECT_EQ (fewest, 3u);
  EXPECT_EQ (most, 5u);
}

TEST (PartialShape, OneSeedOneRegion)
{
  Cloud sphere;
  Triangles triangles;
  fineSphere (sphere, triangles);
  for (PartialKind kind : {PartialKind::CUTS, PartialKind::TWO_CUTS, PartialKind::HOLES}) {
    const PartialRegion a = regionOf (sphere, triangles, kind, 7), b = regionOf (sphere, triangles, kind, 7),
                        c = regionOf (sphere, triangles, kind, 8);
    EXPECT_EQ (a.planes, b.planes);
    EXPECT_EQ (a.holes, b.holes);
    EXPECT_FALSE (a.planes == c.planes && a.holes == c.holes) << partialKindName (kind);
  }
}

TEST (PartialShape, PointsAreKeptAsTheRegionSays)
{
  PartialRegion region;
  region.planes.push_back (Eigen::Vector4f (0, 0, 1, 0.5f));  // z <= 0.5
  region.holes.push_back (Eigen::Vector4f (1, 0, 0, 0.25f));  // not within 0.25 of (1, 0, 0)
  Cloud cloud;
  cloud.push_back ({0, 0, 0});
  cloud.push_back ({0, 0, 0.6f});
  cloud.push_back ({1.1f, 0, 0});
  cloud.push_back ({1.3f, 0, 0});
  EXPECT_EQ (region.containedPoints (cloud), (std::vector<bool>{true, false, false, true}));
  // Triangles by their centroids: (0, 0, 0.2) is kept, (1.1, 0, 0) is in the hole; one naming
  // no vertex is left out.
  const Triangles triangles = {{0, 0, 1}, {2, 2, 2}, {0, 1, 4}};
  EXPECT_EQ (region.containedTriangles (cloud, triangles), (Triangles{{0, 0, 1}}));
}

TEST (PartialShape, BadMeshesAreRefused)
{
  Cloud sphere;
  Triangles triangles;
  test::icosphere (1, sphere, triangles);
  PartialRegion region;
  region.planes.push_back (Eigen::Vector4f (1, 0, 0, 0));
  std::string error;
  Random random (1);
  Triangles naming_none = triangles;
  naming_none[3][1] = int (sphere.size ());
  EXPECT_FALSE (drawPartialRegion (sphere, naming_none, PartialKind::CUTS, random, region, error));
  EXPECT_NE (error.find ("names vertex"), std::string::npos) << error;
  Cloud not_finite = sphere;
  not_finite[0].x = std::numeric_limits<float>::quiet_NaN ();
  EXPECT_FALSE (drawPartialRegion (not_finite, triangles, PartialKind::HOLES, random, region, error));
  EXPECT_NE (error.find ("not finite"), std::string::npos) << error;
  EXPECT_FALSE (drawPartialRegion (sphere, {}, PartialKind::CUTS, random, region, error));
  EXPECT_NE (error.find ("no area"), std::string::npos) << error;
  // Refused draws leave the region as it was.
  ASSERT_EQ (region.planes.size (), 1u);
  EXPECT_EQ (region.planes[0], Eigen::Vector4f (1, 0, 0, 0));
}
