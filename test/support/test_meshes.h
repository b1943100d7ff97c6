#pragma once
// Meshes with known geometry for the tests of operators on shapes.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

namespace pcl {
namespace symmatch {
namespace test {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using Triangles = std::vector<Eigen::Vector3i>;

/** \brief A unit icosphere: an icosahedron whose triangles are split in four levels times,
 * new vertices projected to the sphere (10 * 4^levels + 2 vertices).
 */
inline void
icosphere (int levels, Cloud& cloud, Triangles& triangles)
{
  const double g = (1.0 + std::sqrt (5.0)) / 2.0;
  std::vector<Eigen::Vector3d> points = {{-1, g, 0},  {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                                         {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  for (Eigen::Vector3d& point : points)
    point.normalize ();
  triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
               {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
               {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<int, int>, int> midpoints;
    auto midpoint = [&] (int a, int b) {
      const auto key = std::minmax (a, b);
      const auto found = midpoints.find (key);
      if (found != midpoints.end ())
        return found->second;
      points.push_back ((points[a] + points[b]).normalized ());
      const int index = static_cast<int> (points.size ()) - 1;
      midpoints.emplace (key, index);
      return index;
    };
    Triangles finer;
    for (const Eigen::Vector3i& t : triangles) {
      const int ab = midpoint (t[0], t[1]), bc = midpoint (t[1], t[2]), ca = midpoint (t[2], t[0]);
      finer.insert (finer.end (), {{t[0], ab, ca}, {t[1], bc, ab}, {t[2], ca, bc}, {ab, bc, ca}});
    }
    triangles = std::move (finer);
  }
  cloud.clear ();
  for (const Eigen::Vector3d& point : points)
    cloud.push_back (pcl::PointXYZ (static_cast<float> (point.x ()), static_cast<float> (point.y ()),
                                    static_cast<float> (point.z ())));
}

/** \brief The unit square as a (cells + 1)^2 grid of vertices, each cell split along
 * alternating diagonals so that the mesh has no preferred direction.
 */
/** \brief The vertex farthest from v: on an icosphere, its antipode. */
inline int
antipode (const Cloud& cloud, int v)
{
  int best = v;
  float farthest = 0.0f;
  for (std::size_t i = 0; i < cloud.size (); ++i) {
    const float d = (cloud[i].getVector3fMap () - cloud[v].getVector3fMap ()).squaredNorm ();
    if (d > farthest) {
      farthest = d;
      best = static_cast<int> (i);
    }
  }
  return best;
}

inline void
flatGrid (int cells, Cloud& cloud, Triangles& triangles)
{
  cloud.clear ();
  triangles.clear ();
  for (int y = 0; y <= cells; ++y)
    for (int x = 0; x <= cells; ++x)
      cloud.push_back (pcl::PointXYZ (static_cast<float> (x) / cells, static_cast<float> (y) / cells, 0.0f));
  auto at = [cells] (int x, int y) { return y * (cells + 1) + x; };
  for (int y = 0; y < cells; ++y)
    for (int x = 0; x < cells; ++x) {
      const int a = at (x, y), b = at (x + 1, y), c = at (x + 1, y + 1), d = at (x, y + 1);
      if ((x + y) % 2 == 0)
        triangles.insert (triangles.end (), {{a, b, c}, {a, c, d}});
      else
        triangles.insert (triangles.end (), {{a, b, d}, {b, c, d}});
    }
}

}  // namespace test
}  // namespace symmatch
}  // namespace pcl
