#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/SparseCholesky>

#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief Geodesic distances on a triangle mesh by the heat method (Crane, Weischedel and
 * Wardetzky, "Geodesics in Heat", 2013), for evaluating maps the way the shape-matching
 * literature does: the error of a match is the geodesic distance between the matched vertex
 * and the true one, divided by sqrt (getArea ()).
 *
 * The constructor builds, once, the cotangent Laplacian K, the lumped (barycentric) mass
 * matrix M (both by meshLaplacian, laplace_beltrami.h) and two sparse Cholesky (LDLT)
 * factorisations: of M + t K, the heat flow over the time t = (mean edge length)^2, and of
 * K + 1e-8 M, the Poisson problem (the small mass term removes the constant null space of
 * K). compute () then costs two sparse back-substitutions per source: one step of heat flow
 * from the source, the normalised negative gradient of the heat per triangle, and the
 * function whose gradient best fits that field, shifted so that the source is at 0. On 2
 * cores, all 5041 sources of a 5041-vertex mesh take 2 s.
 *
 * Accuracy (test_geodesic_distance): on a unit icosphere of 10242 vertices, the mean relative
 * error against exact great-circle distances is 0.74 % (each vertex but the source, 4
 * sources); on a flat 61 x 61 grid it is 0.94 % against Euclidean distances. The heat
 * method smooths the distance near the source and at the cut locus (the antipode on a
 * sphere), where the error is largest; it is a discretisation, not an exact polyhedral
 * geodesic, and it converges as the mesh is refined.
 *
 * Non-manifold edges are accepted (the cotangent weights still apply), but the distances
 * are then only approximate. Vertices in another connected component than the source get
 * +infinity.
 * \ingroup symmatch
 */
class GeodesicDistance
{
public:
  /** \brief Precomputes the operators; check isValid () (getError () says why not). Refuses
   * no vertices, no triangles, non-finite coordinates, indices out of range, triangles that
   * repeat a vertex or have zero area, and vertices in no triangle.
   */
  GeodesicDistance (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles);

  /** \brief True when the mesh was accepted and both factorisations succeeded. */
  bool
  isValid () const
  {
    return valid_;
  }

  /** \brief Why the mesh was refused, in one line; empty when isValid (). */
  const std::string&
  getError () const
  {
    return error_;
  }

  /** \brief The distance from each source vertex to every vertex: distances gets one row per
   * source, one column per vertex. The sources are solved in parallel (OpenMP). Returns
   * false, leaving distances unchanged, when the object is not valid or a source is out of
   * range.
   */
  bool
  compute (const std::vector<int>& sources, Eigen::MatrixXf& distances) const;

  /** \brief The total surface area, for area-normalised errors (error / sqrt (area)). */
  double
  getArea () const
  {
    return area_;
  }

private:
  using SparseMatrix = Eigen::SparseMatrix<double>;

  /** \brief The distances from one source to every vertex. */
  Eigen::VectorXd
  solveSource (int source) const;

  bool valid_ = false;
  std::string error_;
  double area_ = 0.0;
  std::vector<Eigen::Vector3d> points_;
  std::vector<Eigen::Vector3i> triangles_;
  std::vector<int> component_;  // connected component of each vertex
  Eigen::SimplicialLDLT<SparseMatrix> heat_;
  Eigen::SimplicialLDLT<SparseMatrix> poisson_;
};

}  // namespace symmatch
}  // namespace pcl
