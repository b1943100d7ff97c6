#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/SparseCore>

#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief The Laplace-Beltrami operator of a triangle mesh, K phi = lambda M phi, with what
 * else the one pass over the triangles gives for free (GeodesicDistance needs all of it).
 * \ingroup symmatch
 */
struct MeshLaplacian
{
  /** \brief The cotangent stiffness K: symmetric, positive semi-definite, rows sum to 0. */
  Eigen::SparseMatrix<double> stiffness;
  /** \brief The lumped (barycentric) mass: a third of the area of each incident triangle. */
  Eigen::VectorXd mass;
  /** \brief The total surface area. */
  double area = 0.0;
  /** \brief The mean length over the triangles' edges (of a closed mesh, over its edges). */
  double mean_edge_length = 0.0;
  /** \brief A representative vertex of each vertex's connected component. */
  std::vector<int> component;
};

/** \brief Builds the cotangent Laplacian of a triangle mesh.
 *
 * Refuses no vertices, no triangles, non-finite coordinates, indices out of range,
 * triangles that repeat a vertex or have zero area, and vertices in no triangle (their mass
 * would be 0). Non-manifold edges are accepted. Returns false with a one-line reason;
 * laplacian is then left unchanged.
 */
bool
meshLaplacian (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
               MeshLaplacian& laplacian, std::string& error);

/** \brief The surface area of a triangle mesh, in double precision: MeshLaplacian::area, and
 * the length unit of the evaluation (sqrt (area)) and of its descriptors' radii. Every index
 * must name a vertex (as loadMesh and loadDatasetShape ensure).
 */
double
surfaceArea (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles);

/** \brief meshLaplacian, the stiffness and mass only; both are left unchanged on failure. */
bool
meshLaplacian (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
               Eigen::SparseMatrix<double>& stiffness, Eigen::VectorXd& mass, std::string& error);

/** \brief A Laplacian for a point cloud without faces, from local Delaunay triangles.
 *
 * For each point: its nearest neighbours (min (neighbours, size - 1) of them), their
 * tangent plane by PCA, and the neighbours projected onto it; the point's Voronoi cell
 * among the projected neighbours gives its Delaunay one-ring, each pair of neighbours whose
 * cell edges meet at a cell vertex one triangle (centre, a, b). At a boundary, where the
 * cell is unbounded, the open side yields no triangle. Each such triangle adds, in 3D, its
 * cotangent weights to its edges and a third of its area to each of its vertices, scaled by
 * 1/3 because a triangle is usually found from each of its three corners (the local
 * Delaunay, or "tufted", idea of Sharp and Crane 2020 and of Liu et al.). So K is
 * symmetric, positive semi-definite and its rows sum to 0, and M sums to about the area.
 *
 * Refuses an empty cloud, fewer than 3 points, neighbours < 2, non-finite coordinates,
 * points that coincide and points whose neighbourhood forms no triangle (all neighbours on
 * a line through it). Returns false with a one-line reason; the outputs are then unchanged.
 */
bool
cloudLaplacian (const pcl::PointCloud<pcl::PointXYZ>& cloud, int neighbours, Eigen::SparseMatrix<double>& stiffness,
                Eigen::VectorXd& mass, std::string& error);

/** \brief The first eigenpairs of a Laplacian, K phi = lambda M phi.
 * \ingroup symmatch
 */
struct LaplacianBasis
{
  /** \brief Ascending; the first is 0 (up to rounding) for a connected shape. */
  Eigen::VectorXd eigenvalues;
  /** \brief One column per eigenvalue, one row per point, M-orthonormal: B^T M B = I. */
  Eigen::MatrixXd eigenvectors;
  /** \brief The diagonal of M. */
  Eigen::VectorXd mass;
};

/** \brief The count smallest eigenpairs of K phi = lambda M phi, M diagonal.
 *
 * Solves the symmetric problem M^-1/2 K M^-1/2 y = lambda y by Lanczos in shift-invert mode
 * (Spectra), the shift slightly below 0 so that the zero eigenvalue is found too, and
 * returns phi = M^-1/2 y. The start vector is fixed, so equal input gives equal output.
 * Needs 1 <= count < size of K. Refuses a non-square or asymmetric K, non-finite entries, a
 * mass of the wrong size or not positive, and no convergence. Returns false with a one-line
 * reason; basis is then left unchanged.
 */
bool
computeBasis (const Eigen::SparseMatrix<double>& stiffness, const Eigen::VectorXd& mass, int count,
              LaplacianBasis& basis, std::string& error);

/** \brief computeBasis of a shape: of its mesh Laplacian when triangles is not empty, else of
 * its cloud Laplacian (30 neighbours).
 */
bool
computeShapeBasis (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
                   int count, LaplacianBasis& basis, std::string& error);

/** \brief computeShapeBasis of a shape read from path, vertices being what loadShape read:
 * of its mesh Laplacian when path is an OFF file (the extension .off, case-insensitive) with
 * faces, else of its cloud Laplacian, since an OFF file without (usable) faces is a point
 * cloud, as loadShape reads it. used_mesh tells which. Returns false with a one-line reason
 * that names path; basis and used_mesh are then left unchanged.
 */
bool
computeFileBasis (const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& vertices, int count,
                  LaplacianBasis& basis, bool& used_mesh, std::string& error);

}  // namespace symmatch
}  // namespace pcl
