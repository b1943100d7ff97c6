#pragma once
// Partial shapes, as a scanner or an occlusion leaves them: a region of space that keeps part
// of a mesh's surface (cut by planes, or with balls taken out), drawn from a seed so that the
// same shape is always cut the same way, and applicable to any points of the shape (its
// vertices, samples of its surface, a training cloud).

#include <pcl/symmatch/eigen_abi.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief The library's seeded generator (internal; its streams are part of a run's state). */
class Random;

/** \brief How a shape is made partial (doc/evaluation.md, "Partial shapes").
 * \ingroup symmatch
 */
enum class PartialKind
{
  NONE,      //!< the whole shape
  CUTS,      //!< one random plane keeps 50-90 % of the surface
  TWO_CUTS,  //!< two random planes together keep 50-90 % of it
  HOLES      //!< 3 to 5 balls take out 10-40 % of it in all
};

/** \brief "none", "cuts", "two_cuts" or "holes". */
std::string
partialKindName (PartialKind kind);

/** \brief Reads a name of partialKindName; false (kind unchanged) for another. */
bool
parsePartialKind (const std::string& name, PartialKind& kind);

/** \brief A region of space: the intersection of half-spaces, without some balls. A point of
 * a shape is kept when the region contains it.
 * \ingroup symmatch
 */
struct PartialRegion
{
  /** \brief Half-spaces n.p <= d, as (n, d), n a unit normal. */
  std::vector<Eigen::Vector4f> planes;
  /** \brief Balls |p - c| < r taken out, as (c, r). */
  std::vector<Eigen::Vector4f> holes;

  /** \brief Whether p is in every half-space and in no ball. */
  bool
  contains (const Eigen::Vector3f& p) const;

  /** \brief Per point of cloud, whether the region contains it. */
  std::vector<bool>
  containedPoints (const pcl::PointCloud<pcl::PointXYZ>& cloud) const;

  /** \brief The triangles of the mesh the region keeps: those whose centroids it contains,
   * as drawPartialRegion counts them. Triangles naming no vertex are left out.
   */
  std::vector<Eigen::Vector3i>
  containedTriangles (const pcl::PointCloud<pcl::PointXYZ>& vertices,
                      const std::vector<Eigen::Vector3i>& triangles) const;
};

/** \brief Draws the region of kind for the mesh (vertices, triangles) from random alone, so
 * that one generator state cuts a shape the same way on every machine. Fractions of the
 * surface are of the triangles' areas, a triangle counting as inside or outside as its
 * centroid is.
 *  - CUTS: a fraction f uniform in [0.5, 0.9], a normal n uniform on the sphere; the plane
 *    normal to n that keeps f of the area.
 *  - TWO_CUTS: f as for CUTS; a first plane keeps sqrt (f) of the area, a second one (its own
 *    normal) keeps f of the whole among what the first kept.
 *  - HOLES: a fraction h uniform in [0.1, 0.4] and a count k uniform in {3, 4, 5}; each ball in
 *    turn is centred on a triangle of the kept surface picked by area, and takes out its
 *    nearest triangles until h j / k of the surface is gone after ball j.
 * NONE gives the whole space. Returns false with a one-line reason, leaving region unchanged,
 * for a triangle naming no vertex, a corner that is not finite or a surface of zero area.
 */
bool
drawPartialRegion (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
                   PartialKind kind, Random& random, PartialRegion& region, std::string& error);

/** \brief The fraction of the mesh's area whose triangles the region contains (by their
 * centroids, as drawPartialRegion counts); 0 for a mesh of no area.
 */
double
keptAreaFraction (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
                  const PartialRegion& region);

}  // namespace symmatch
}  // namespace pcl
