#include "common/random.h"
#include <pcl/symmatch/data/partial_shape.h>
#include <pcl/symmatch/data/surface_sampling.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace pcl {
namespace symmatch {

namespace {

/** \brief The triangles of a mesh as drawPartialRegion weighs them. */
struct Triangles
{
  std::vector<double> areas;
  std::vector<Eigen::Vector3d> centroids;
  double total = 0.0;
};

/** \brief The plane of normal n that keeps, of the triangles listed in kept, those of
 * smallest n.c until their area reaches target; kept becomes them.
 */
Eigen::Vector4f
cutPlane (const Triangles& mesh, const Eigen::Vector3d& n, double target, std::vector<std::size_t>& kept)
{
  std::vector<double> height (mesh.areas.size ());
  for (std::size_t t : kept)
    height[t] = n.dot (mesh.centroids[t]);
  std::sort (kept.begin (), kept.end (),
             [&] (std::size_t a, std::size_t b) { return height[a] < height[b] || (height[a] == height[b] && a < b); });
  double area = 0.0;
  std::size_t count = 0;
  while (count < kept.size () && area < target)
    area += mesh.areas[kept[count++]];
  // Halfway to the next triangle, so that a centroid is never on the plane (kept is never
  // empty here and target is positive, so count is at least 1).
  const double last = height[kept[count - 1]];
  const double offset = count < kept.size () ? 0.5 * (last + height[kept[count]]) : last + 1.0;
  kept.resize (count);
  return Eigen::Vector4f (float (n.x ()), float (n.y ()), float (n.z ()), float (offset));
}

Eigen::Vector3d
randomDirection (Random& random)
{
  const std::array<double, 3> d = random.unitVector ();
  return Eigen::Vector3d (d[0], d[1], d[2]);
}

}  // namespace

std::string
partialKindName (PartialKind kind)
{
  switch (kind) {
  case PartialKind::CUTS:
    return "cuts";
  case PartialKind::TWO_CUTS:
    return "two_cuts";
  case PartialKind::HOLES:
    return "holes";
  default:
    return "none";
  }
}

bool
parsePartialKind (const std::string& name, PartialKind& kind)
{
  for (PartialKind k : {PartialKind::NONE, PartialKind::CUTS, PartialKind::TWO_CUTS, PartialKind::HOLES})
    if (name == partialKindName (k)) {
      kind = k;
      return true;
    }
  return false;
}

bool
PartialRegion::contains (const Eigen::Vector3f& p) const
{
  for (const Eigen::Vector4f& plane : planes)
    if (plane.head<3> ().dot (p) > plane[3])
      return false;
  for (const Eigen::Vector4f& hole : holes)
    if ((p - hole.head<3> ()).squaredNorm () < hole[3] * hole[3])
      return false;
  return true;
}

std::vector<bool>
PartialRegion::containedPoints (const pcl::PointCloud<pcl::PointXYZ>& cloud) const
{
  std::vector<bool> inside (cloud.size ());
  for (std::size_t i = 0; i < cloud.size (); ++i)
    inside[i] = contains (cloud[i].getVector3fMap ());
  return inside;
}

std::vector<Eigen::Vector3i>
PartialRegion::containedTriangles (const pcl::PointCloud<pcl::PointXYZ>& vertices,
                                   const std::vector<Eigen::Vector3i>& triangles) const
{
  const int n = int (vertices.size ());
  std::vector<Eigen::Vector3i> kept;
  for (const Eigen::Vector3i& t : triangles) {
    if ((t.array () < 0).any () || (t.array () >= n).any ())
      continue;
    const Eigen::Vector3f centroid =
        (vertices[t[0]].getVector3fMap () + vertices[t[1]].getVector3fMap () + vertices[t[2]].getVector3fMap ()) / 3.0f;
    if (contains (centroid))
      kept.push_back (t);
  }
  return kept;
}

bool
drawPartialRegion (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
                   PartialKind kind, Random& random, PartialRegion& region, std::string& error)
{
  Triangles mesh;
  if (!triangleMeasures (vertices, triangles, mesh.areas, mesh.centroids, error))
    return false;
  mesh.total = std::accumulate (mesh.areas.begin (), mesh.areas.end (), 0.0);
  if (!(mesh.total > 0.0) || !std::isfinite (mesh.total)) {
    error = "the surface has no area to cut";
    return false;
  }
  PartialRegion out;
  std::vector<std::size_t> kept (triangles.size ());
  std::iota (kept.begin (), kept.end (), std::size_t (0));
  if (kind == PartialKind::CUTS || kind == PartialKind::TWO_CUTS) {
    const double fraction = random.uniform (0.5, 0.9);
    if (kind == PartialKind::TWO_CUTS)
      out.planes.push_back (cutPlane (mesh, randomDirection (random), std::sqrt (fraction) * mesh.total, kept));
    out.planes.push_back (cutPlane (mesh, randomDirection (random), fraction * mesh.total, kept));
  }
  else if (kind == PartialKind::HOLES) {
    const double removed = random.uniform (0.1, 0.4);
    const int count = 3 + int (random.uniformIndex (3));
    double area_left = mesh.total;
    for (int j = 1; j <= count && !kept.empty (); ++j) {
      // The centre: a kept triangle picked by area.
      double pick = random.uniform () * area_left;
      std::size_t centre = kept.back ();
      for (std::size_t t : kept) {
        pick -= mesh.areas[t];
        if (pick < 0.0) {
          centre = t;
          break;
        }
      }
      const Eigen::Vector3d c = mesh.centroids[centre];
      std::vector<double> distance (triangles.size ());
      for (std::size_t t : kept)
        distance[t] = (mesh.centroids[t] - c).norm ();
      std::sort (kept.begin (), kept.end (), [&] (std::size_t a, std::size_t b) {
        return distance[a] < distance[b] || (distance[a] == distance[b] && a < b);
      });
      const double goal = mesh.total * (1.0 - removed * j / count);
      std::size_t taken = 0;
      while (taken < kept.size () && area_left > goal)
        area_left -= mesh.areas[kept[taken++]];
      if (taken == 0)
        continue;
      // Halfway to the next kept triangle, so that no centroid is on the sphere.
      const double radius = taken < kept.size () ? 0.5 * (distance[kept[taken - 1]] + distance[kept[taken]])
                                                 : distance[kept[taken - 1]] * 1.001 + 1e-9;
      out.holes.push_back (Eigen::Vector4f (float (c.x ()), float (c.y ()), float (c.z ()), float (radius)));
      kept.erase (kept.begin (), kept.begin () + long (taken));
    }
  }
  region = std::move (out);
  return true;
}

double
keptAreaFraction (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
                  const PartialRegion& region)
{
  std::vector<double> areas, kept_areas;
  std::vector<Eigen::Vector3d> centroids;
  std::string error;
  if (!triangleMeasures (vertices, triangles, areas, centroids, error) ||
      !triangleMeasures (vertices, region.containedTriangles (vertices, triangles), kept_areas, centroids, error))
    return 0.0;
  const double total = std::accumulate (areas.begin (), areas.end (), 0.0);
  return total > 0.0 ? std::accumulate (kept_areas.begin (), kept_areas.end (), 0.0) / total : 0.0;
}

}  // namespace symmatch
}  // namespace pcl
