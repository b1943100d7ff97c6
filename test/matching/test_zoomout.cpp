#include "common/random.h"
#include <pcl/symmatch/matching/zoomout.h>

#include "support/test_meshes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numeric>
#include <set>
#include <string>

using namespace pcl::symmatch;
using namespace pcl::symmatch::test;

namespace {

/** \brief A flat grid shape with unit cells: the cells (x, y) of a cells_x x cells_y
 * rectangle that keep (x, y) says to keep, alternating diagonals. grid[y][x] is the index of
 * vertex (x, y), -1 where no kept cell touches it.
 */
template <typename Keep>
void
gridShape (int cells_x, int cells_y, Keep keep, Cloud& cloud, Triangles& triangles, std::vector<std::vector<int>>& grid)
{
  grid.assign (cells_y + 1, std::vector<int> (cells_x + 1, -1));
  cloud.clear ();
  triangles.clear ();
  auto vertex = [&] (int x, int y) {
    if (grid[y][x] < 0) {
      grid[y][x] = static_cast<int> (cloud.size ());
      cloud.push_back (pcl::PointXYZ (static_cast<float> (x), static_cast<float> (y), 0.0f));
    }
    return grid[y][x];
  };
  for (int y = 0; y < cells_y; ++y)
    for (int x = 0; x < cells_x; ++x) {
      if (!keep (x, y))
        continue;
      const int a = vertex (x, y), b = vertex (x + 1, y), c = vertex (x + 1, y + 1), d = vertex (x, y + 1);
      if ((x + y) % 2 == 0)
        triangles.insert (triangles.end (), {{a, b, c}, {a, c, d}});
      else
        triangles.insert (triangles.end (), {{a, b, d}, {b, c, d}});
    }
}

/** \brief A noisy version of a true map: each entry moved to a random grid vertex up to 3
 * cells away (as the source sees it), a fraction of random entries and of -1 entries.
 */
std::vector<int>
noisyMap (const std::vector<int>& truth, const Cloud& source, const std::vector<std::vector<int>>& grid,
          int target_size, double wrong, double unmatched, std::uint64_t seed)
{
  Random random (seed);
  std::vector<int> map (truth.size ());
  for (std::size_t i = 0; i < truth.size (); ++i) {
    const double kind = random.uniform ();
    if (kind < wrong) {
      map[i] = static_cast<int> (random.uniformIndex (target_size));
      continue;
    }
    if (kind < wrong + unmatched) {
      map[i] = -1;
      continue;
    }
    const int x = static_cast<int> (source[i].x) + static_cast<int> (random.uniformIndex (7)) - 3;
    const int y = static_cast<int> (source[i].y) + static_cast<int> (random.uniformIndex (7)) - 3;
    const bool inside = y >= 0 && y < static_cast<int> (grid.size ()) && x >= 0 &&
                        x < static_cast<int> (grid[y].size ()) && grid[y][x] >= 0;
    map[i] = truth[inside ? grid[y][x] : i];
  }
  return map;
}

/** \brief The mean distance on the target between where map and truth send each point. */
double
meanError (const Cloud& target, const std::vector<int>& map, const std::vector<int>& truth)
{
  double sum = 0.0;
  for (std::size_t i = 0; i < map.size (); ++i)
    sum += (target[map[i]].getVector3fMap () - target[truth[i]].getVector3fMap ()).norm ();
  return sum / static_cast<double> (map.size ());
}

LaplacianBasis
basisOf (const Cloud& cloud, const Triangles& triangles, int count)
{
  LaplacianBasis basis;
  std::string error;
  EXPECT_TRUE (computeShapeBasis (cloud, triangles, count, basis, error)) << error;
  return basis;
}

/** \brief An L-shaped grid (no symmetry), 60 x 36 cells less a 24 x 16 corner. */
bool
lShape (int x, int y)
{
  return x < 36 || y < 20;
}

/** \brief The L-shaped grid's vertices moved by place (a function of a flat vertex) and
 * shuffled by truth (flat vertex i becomes target vertex truth[i]), with its triangles.
 */
template <typename Place>
void
shuffledCopy (const Cloud& flat, const Triangles& triangles, const std::vector<int>& truth, Place place, Cloud& out,
              Triangles& out_triangles)
{
  out = Cloud (static_cast<std::uint32_t> (flat.size ()), 1);
  for (std::size_t i = 0; i < flat.size (); ++i)
    out[truth[i]] = place (flat[i]);
  out_triangles.clear ();
  for (const Eigen::Vector3i& t : triangles)
    out_triangles.push_back ({truth[t[0]], truth[t[1]], truth[t[2]]});
}

}  // namespace

TEST (ZoomOut, RecoversTheMapBetweenABentAndAFlatShape)
{
  Cloud flat;
  Triangles triangles;
  std::vector<std::vector<int>> grid;
  gridShape (60, 36, lShape, flat, triangles, grid);
  const int n = static_cast<int> (flat.size ());
  // The target: the same surface rolled onto a cylinder (an isometry), vertices shuffled.
  Random random (7);
  const std::vector<int> truth = random.sampleWithoutReplacement (n, n);
  const double radius = 15.0;
  Cloud bent;
  Triangles bent_triangles;
  shuffledCopy (
      flat, triangles, truth,
      [&] (const pcl::PointXYZ& p) {
        const double angle = p.x / radius;
        return pcl::PointXYZ (static_cast<float> (radius * std::sin (angle)), p.y,
                              static_cast<float> (radius * (1.0 - std::cos (angle))));
      },
      bent, bent_triangles);

  const LaplacianBasis source = basisOf (flat, triangles, 100);
  const std::vector<int> start = noisyMap (truth, flat, grid, n, 0.2, 0.1, 11);
  std::vector<int> counted = start;
  for (std::size_t i = 0; i < counted.size (); ++i)
    if (counted[i] < 0)
      counted[i] = static_cast<int> (random.uniformIndex (n));  // an unmatched point counts as a random one
  const double before = meanError (bent, counted, truth);
  // The target as a mesh, and as a cloud (its vertices only, the cloud Laplacian).
  for (const bool mesh : {true, false}) {
    const LaplacianBasis target = basisOf (bent, mesh ? bent_triangles : Triangles (), 100);
    std::vector<int> map = start;
    std::string error;
    ASSERT_TRUE (zoomOut (source, target, ZoomOutOptions (), map, error)) << error;
    ASSERT_EQ (map.size (), truth.size ());
    for (int j : map)
      ASSERT_TRUE (j >= 0 && j < n);
    const double after = meanError (bent, map, truth);
    std::cout << "L shape " << n << " vertices, flat mesh to bent " << (mesh ? "mesh" : "cloud") << ": mean error "
              << before << " -> " << after << " cells\n";
    // Measured: 8.07 -> 0 (mesh: every point recovered) and -> 0.023 (cloud).
    EXPECT_LT (after, 0.25);
  }
}

TEST (ZoomOut, BothWaysRecoversTheMapAsAOneToOneMap)
{
  Cloud flat;
  Triangles triangles;
  std::vector<std::vector<int>> grid;
  gridShape (60, 36, lShape, flat, triangles, grid);
  const int n = static_cast<int> (flat.size ());
  Random random (3);
  const std::vector<int> truth = random.sampleWithoutReplacement (n, n);
  // The target: the same surface stretched by 30 % along y, far from an isometry, vertices
  // shuffled; a start with many wrong entries.
  Cloud stretched;
  Triangles stretched_triangles;
  shuffledCopy (
      flat, triangles, truth, [] (const pcl::PointXYZ& p) { return pcl::PointXYZ (p.x, 1.3f * p.y, 0.0f); }, stretched,
      stretched_triangles);
  const LaplacianBasis source = basisOf (flat, triangles, 100), target = basisOf (stretched, stretched_triangles, 100);
  const std::vector<int> start = noisyMap (truth, flat, grid, n, 0.4, 0.1, 5);
  double errors[2];
  std::size_t images[2];
  for (const bool both : {false, true}) {
    ZoomOutOptions options;
    options.both_ways = both;
    std::vector<int> map = start;
    std::string error;
    ASSERT_TRUE (zoomOut (source, target, options, map, error)) << error;
    errors[both] = meanError (stretched, map, truth);
    images[both] = std::set<int> (map.begin (), map.end ()).size ();
    std::cout << (both ? "both ways" : "one way") << ": mean error " << errors[both] << " cells, " << images[both]
              << " of " << n << " target points hit\n";
  }
  // Measured: one way 0.130 cells, 1682 points hit; both ways 0.116 cells, 1693.
  EXPECT_LT (errors[1], 0.25);
  EXPECT_GE (images[1], images[0]);

  ZoomOutOptions refused;
  refused.both_ways = refused.partial = true;
  std::vector<int> map = start;
  std::string error;
  EXPECT_FALSE (zoomOut (source, target, refused, map, error));
  EXPECT_NE (error.find ("square maps"), std::string::npos) << error;
  EXPECT_EQ (map, start);
}

TEST (ZoomOut, KeepsTheIdentityAndRefinesASymmetry)
{
  // A 40 x 24 rectangle: its alternating diagonals make it exactly mirror symmetric in x.
  Cloud cloud;
  Triangles triangles;
  std::vector<std::vector<int>> grid;
  gridShape (
      40, 24, [] (int, int) { return true; }, cloud, triangles, grid);
  const int n = static_cast<int> (cloud.size ());
  const LaplacianBasis basis = basisOf (cloud, triangles, 60);
  ZoomOutOptions options;
  options.k_start = 10;
  options.k_end = 60;
  options.step = 7;  // 10, 17, ..., 52, then 60
  std::vector<int> identity (n);
  std::iota (identity.begin (), identity.end (), 0);
  std::vector<int> map = identity;
  std::string error;
  ASSERT_TRUE (zoomOut (basis, basis, options, map, error)) << error;
  int fixed = 0;
  for (int i = 0; i < n; ++i)
    fixed += map[i] == i;
  EXPECT_EQ (n, fixed);

  std::vector<int> mirror (n);
  for (int i = 0; i < n; ++i)
    mirror[i] = grid[static_cast<int> (cloud[i].y)][40 - static_cast<int> (cloud[i].x)];
  map = noisyMap (mirror, cloud, grid, n, 0.2, 0.0, 5);
  const double before = meanError (cloud, map, mirror);
  ASSERT_TRUE (zoomOut (basis, basis, options, map, error)) << error;
  const double after = meanError (cloud, map, mirror);
  std::cout << "rectangle " << n << " vertices, mirror symmetry: mean error " << before << " -> " << after
            << " cells\n";
  // Measured: 4.94 -> 0.
  EXPECT_LT (after, 0.25);
}

TEST (ZoomOut, ThreadCountDoesNotChangeTheMap)
{
  Cloud cloud;
  Triangles triangles;
  flatGrid (70, cloud, triangles);
  const LaplacianBasis basis = basisOf (cloud, triangles, 100);
  const int n = static_cast<int> (cloud.size ());
  std::vector<int> start (n);
  Random random (2);
  for (int i = 0; i < n; ++i)
    start[i] = random.uniform () < 0.5 ? i : static_cast<int> (random.uniformIndex (n));
  std::vector<int> maps[2];
  for (const int threads : {1, 2}) {
    ZoomOutOptions options;
    options.threads = threads;
    std::vector<int>& map = maps[threads - 1];
    map = start;
    std::string error;
    ASSERT_TRUE (zoomOut (basis, basis, options, map, error)) << error;
  }
  // Threads split the products' output, not their sums: the maps agree (up to rounding ties).
  int same = 0;
  for (int i = 0; i < n; ++i)
    same += maps[0][i] == maps[1][i];
  EXPECT_GE (same, n - 5);
}

TEST (ZoomOut, BadInputIsRefused)
{
  Cloud cloud;
  Triangles triangles;
  flatGrid (10, cloud, triangles);
  const LaplacianBasis basis = basisOf (cloud, triangles, 30);
  const int n = static_cast<int> (cloud.size ());
  std::vector<int> good (n);
  std::iota (good.begin (), good.end (), 0);
  auto refusal = [&] (const LaplacianBasis& source, const ZoomOutOptions& options, std::vector<int> map) {
    const std::vector<int> original = map;
    std::string error;
    EXPECT_FALSE (zoomOut (source, basis, options, map, error));
    EXPECT_EQ (original, map);
    return error;
  };
  ZoomOutOptions options;
  options.k_start = 5;
  options.k_end = 30;
  std::vector<int> map = good;
  std::string error;
  EXPECT_TRUE (zoomOut (basis, basis, options, map, error)) << error;

  ZoomOutOptions bad = options;
  bad.k_end = 31;
  EXPECT_NE (std::string::npos, refusal (basis, bad, good).find ("<= basis size (30)"));
  bad = options;
  bad.k_start = 0;
  EXPECT_NE (std::string::npos, refusal (basis, bad, good).find ("k_start (0)"));
  bad.k_start = 6;
  bad.k_end = 5;
  EXPECT_NE (std::string::npos, refusal (basis, bad, good).find ("k_end (5)"));
  bad = options;
  bad.step = 0;
  EXPECT_NE (std::string::npos, refusal (basis, bad, good).find ("step (0)"));
  bad = options;
  bad.threads = -1;
  EXPECT_NE (std::string::npos, refusal (basis, bad, good).find ("threads"));

  EXPECT_EQ ("the map has 120 entries for 121 source points",
             refusal (basis, options, std::vector<int> (good.begin (), good.end () - 1)));
  map = good;
  map[3] = n;
  EXPECT_NE (std::string::npos, refusal (basis, options, map).find ("map entry 3 is 121"));
  map[3] = -2;
  EXPECT_NE (std::string::npos, refusal (basis, options, map).find ("map entry 3 is -2"));
  std::vector<int> few (n, -1);
  std::iota (few.begin (), few.begin () + 4, 0);
  EXPECT_EQ ("the map matches 4 points, fewer than k_start (5)", refusal (basis, options, few));

  LaplacianBasis broken = basis;
  broken.mass.resize (3);
  EXPECT_NE (std::string::npos, refusal (broken, options, good).find ("source basis is empty or"));
  EXPECT_NE (std::string::npos, refusal (LaplacianBasis (), options, good).find ("source basis is empty"));
  broken = basis;
  broken.eigenvectors (4, 2) = std::nan ("");
  EXPECT_NE (std::string::npos, refusal (broken, options, good).find ("non-finite"));
  map = good;
  EXPECT_FALSE (zoomOut (basis, broken, options, map, error));
  EXPECT_NE (std::string::npos, error.find ("target basis"));
  EXPECT_EQ (good, map);
}

TEST (ZoomOut, PartialMapsAPartToTheWhole)
{
  // The whole: the L shape; the part: its cells left of x = 30 (61 % of its area), as
  // a mesh of its own with its own vertex order.
  Cloud whole, part;
  Triangles whole_triangles, part_triangles;
  std::vector<std::vector<int>> whole_grid, part_grid;
  gridShape (60, 36, lShape, whole, whole_triangles, whole_grid);
  gridShape (
      60, 36, [] (int x, int y) { return x < 30 && lShape (x, y); }, part, part_triangles, part_grid);
  std::vector<int> truth (part.size ());
  for (std::size_t i = 0; i < part.size (); ++i)
    truth[i] = whole_grid[static_cast<int> (part[i].y)][static_cast<int> (part[i].x)];
  const LaplacianBasis source = basisOf (part, part_triangles, 100), target = basisOf (whole, whole_triangles, 100);
  const std::vector<int> start = noisyMap (truth, part, part_grid, static_cast<int> (whole.size ()), 0.2, 0.1, 5);

  std::vector<double> after;
  for (const bool partial : {false, true}) {
    ZoomOutOptions options;
    options.partial = partial;
    std::vector<int> map = start;
    std::string error;
    ASSERT_TRUE (zoomOut (source, target, options, map, error)) << error;
    after.push_back (meanError (whole, map, truth));
    std::cout << "half an L shape to the whole, " << (partial ? "rectangular" : "square") << " maps: mean error "
              << after.back () << " cells\n";
  }
  EXPECT_LT (after[1], 0.5);
  EXPECT_LT (after[1], 0.5 * after[0]);
}

TEST (ZoomOut, PartialMapsOfAShapeAgainstItselfAreSquare)
{
  Cloud shape;
  Triangles triangles;
  std::vector<std::vector<int>> grid;
  gridShape (40, 24, lShape, shape, triangles, grid);
  const LaplacianBasis basis = basisOf (shape, triangles, 40);
  std::vector<int> identity (shape.size ());
  std::iota (identity.begin (), identity.end (), 0);
  const std::vector<int> start = noisyMap (identity, shape, grid, static_cast<int> (shape.size ()), 0.2, 0.1, 3);
  ZoomOutOptions options;
  options.k_end = 40;
  std::vector<int> square = start, rectangular = start;
  std::string error;
  ASSERT_TRUE (zoomOut (basis, basis, options, square, error)) << error;
  options.partial = true;
  ASSERT_TRUE (zoomOut (basis, basis, options, rectangular, error)) << error;
  EXPECT_EQ (rectangular, square);
}
