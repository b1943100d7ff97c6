#pragma once
// Random points on a triangle mesh's surface, spread by area (or by a density that varies
// across the shape), each with the triangle it lies on and that triangle's nearest corner,
// so that a sample carries the ground truth of a vertex.

#include <pcl/symmatch/eigen_abi.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <cstddef>
#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief The library's seeded generator (internal; its streams are part of a run's state). */
class Random;

/** \brief How points are spread over a surface.
 *
 * Uniform: a triangle is picked with probability proportional to its area. Uneven, as a
 * scanner that sees one side more closely: proportional to its area times
 * w = exp (a (p - c).d / r), p the triangle's centroid, c the surface's centroid and r its
 * RMS radius (both area-weighted over the triangles' centroids), d a random unit direction
 * drawn from the generator, and a = ln (ratio) / 2, so that the density one RMS radius
 * ahead of the centroid along d is ratio times the density one RMS radius behind it.
 * \ingroup symmatch
 */
struct SurfaceDensity
{
  /** \brief False: uniform over the area; true: the exponential law along a random direction. */
  bool uneven = false;
  /** \brief The uneven law's density ratio between c + r d and c - r d (at least 1). */
  double ratio = 10.0;
};

/** \brief A sample of a mesh's surface: the points and, per point, the triangle it lies on
 * and the corner of that triangle nearest to it.
 * \ingroup symmatch
 */
struct SurfaceSamples
{
  /** \brief The samples, in the order drawn. */
  pcl::PointCloud<pcl::PointXYZ> points;
  /** \brief Per point, its position in the mesh's triangles. */
  std::vector<int> triangle;
  /** \brief Per point, the vertex of its triangle nearest to it (ties to the earlier corner). */
  std::vector<int> nearest_vertex;
  /** \brief The uneven density's direction d (unit); zero for a uniform density. */
  Eigen::Vector3f direction = Eigen::Vector3f::Zero ();
};

/** \brief Per triangle of the mesh, its area and its centroid. Returns false with a one-line
 * reason, leaving areas and centroids unchanged, for a triangle naming no vertex or a corner
 * that is not finite.
 */
bool
triangleMeasures (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
                  std::vector<double>& areas, std::vector<Eigen::Vector3d>& centroids, std::string& error);

/** \brief Draws count points on the surface of the mesh (vertices, triangles) from random
 * alone: with an uneven density its direction first (uniform on the unit sphere), then per
 * point a triangle (by the law of density) and a uniform point in it (uniform barycentric
 * coordinates), so that one generator state gives the same samples on every machine.
 * Triangles of zero area are never picked. Returns false with a one-line reason, leaving
 * out unchanged, for count 0, no triangles, a triangle naming no vertex, a corner that is
 * not finite, a surface of zero area, or a ratio below 1 or not finite.
 */
bool
sampleSurface (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
               std::size_t count, const SurfaceDensity& density, Random& random, SurfaceSamples& out,
               std::string& error);

}  // namespace symmatch
}  // namespace pcl
