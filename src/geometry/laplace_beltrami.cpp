#include "common/file_extension.h"
#include <pcl/symmatch/geometry/laplace_beltrami.h>
#include <pcl/symmatch/shape_io.h>

#include <pcl/kdtree/kdtree_flann.h>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsShiftSolver.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <numeric>

namespace pcl {
namespace symmatch {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Triplets = std::vector<Eigen::Triplet<double>>;

/** \brief The representative of a vertex's component (union-find with path halving). */
int
findRoot (std::vector<int>& parent, int vertex)
{
  while (parent[vertex] != vertex)
    vertex = parent[vertex] = parent[parent[vertex]];
  return vertex;
}

/** \brief Why a point has a non-finite coordinate, or empty. */
std::string
nonFinitePoint (const pcl::PointCloud<pcl::PointXYZ>& cloud, const char* what)
{
  for (std::size_t i = 0; i < cloud.size (); ++i)
    if (!std::isfinite (cloud[i].x) || !std::isfinite (cloud[i].y) || !std::isfinite (cloud[i].z))
      return std::string (what) + " " + std::to_string (i) + " has a non-finite coordinate";
  return {};
}

/** \brief Twice the area of triangle (a, b, c), or 0 when it is too thin for its cotangents
 * to mean anything (a threshold relative to its longest edge).
 */
double
doubleArea (const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c)
{
  const double double_area = (b - a).cross (c - a).norm ();
  const double longest = std::max ({(b - a).squaredNorm (), (c - b).squaredNorm (), (a - c).squaredNorm ()});
  return double_area > 1e-12 * longest ? double_area : 0.0;
}

/** \brief Adds scale times the cotangent stiffness and the lumped mass of one triangle. */
void
addTriangle (const std::array<int, 3>& triangle, const std::vector<Eigen::Vector3d>& points, double double_area,
             double scale, Triplets& stiffness, Eigen::VectorXd& mass)
{
  for (int c = 0; c < 3; ++c) {
    // The angle at corner c weighs the opposite edge (i, j) by cot / 2.
    const int i = triangle[(c + 1) % 3], j = triangle[(c + 2) % 3], k = triangle[c];
    const Eigen::Vector3d a = points[i] - points[k], b = points[j] - points[k];
    const double weight = scale * 0.5 * a.dot (b) / double_area;
    stiffness.emplace_back (i, j, -weight);
    stiffness.emplace_back (j, i, -weight);
    stiffness.emplace_back (i, i, weight);
    stiffness.emplace_back (j, j, weight);
    mass[k] += scale * double_area / 6.0;
  }
}

/** \brief A convex polygon in the tangent plane, counter-clockwise, with the neighbour whose
 * bisector made each edge (edge e runs from corner e to corner e + 1; -1: the bounding box).
 */
struct VoronoiCell
{
  std::vector<Eigen::Vector2d> corners;
  std::vector<int> edges;
};

/** \brief Keeps the part of the cell closer to the centre (the origin) than to q
 * (Sutherland-Hodgman against one half-plane).
 */
void
clipCell (const Eigen::Vector2d& q, int label, VoronoiCell& cell)
{
  const double limit = 0.5 * q.squaredNorm ();
  VoronoiCell clipped;
  const std::size_t count = cell.corners.size ();
  for (std::size_t e = 0; e < count; ++e) {
    const Eigen::Vector2d& a = cell.corners[e];
    const Eigen::Vector2d& b = cell.corners[(e + 1) % count];
    const double da = a.dot (q) - limit, db = b.dot (q) - limit;
    if (da <= 0.0) {
      clipped.corners.push_back (a);
      clipped.edges.push_back (cell.edges[e]);
    }
    if ((da <= 0.0) != (db <= 0.0)) {
      clipped.corners.push_back (a + (b - a) * (da / (da - db)));
      // Leaving the half-plane, the new edge runs along q's bisector.
      clipped.edges.push_back (da <= 0.0 ? label : cell.edges[e]);
    }
  }
  cell = std::move (clipped);
}

/** \brief The Delaunay triangles (centre, a, b) around one point, from its Voronoi cell
 * among its neighbours projected onto their PCA tangent plane.
 */
std::vector<std::array<int, 3>>
oneRing (int centre, const std::vector<int>& neighbours, const std::vector<Eigen::Vector3d>& points)
{
  Eigen::Vector3d mean = points[centre];
  for (int j : neighbours)
    mean += points[j];
  mean /= static_cast<double> (neighbours.size () + 1);
  Eigen::Matrix3d covariance = (points[centre] - mean) * (points[centre] - mean).transpose ();
  for (int j : neighbours)
    covariance += (points[j] - mean) * (points[j] - mean).transpose ();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> pca (covariance);
  // Ascending eigenvalues: the first axis is the normal, the other two span the plane.
  const Eigen::Vector3d u = pca.eigenvectors ().col (2), v = pca.eigenvectors ().col (1);

  std::vector<Eigen::Vector2d> projected;
  double radius = 0.0;
  for (int j : neighbours) {
    const Eigen::Vector3d d = points[j] - points[centre];
    projected.emplace_back (d.dot (u), d.dot (v));
    radius = std::max (radius, d.norm ());
  }
  // Cell vertices beyond the box belong to slivers at a boundary, which are better dropped.
  const double box = 10.0 * radius;
  VoronoiCell cell{{{-box, -box}, {box, -box}, {box, box}, {-box, box}}, {-1, -1, -1, -1}};
  for (std::size_t j = 0; j < neighbours.size (); ++j)
    // A neighbour straight above or below the centre bounds nothing in the plane.
    if (projected[j].squaredNorm () > 1e-12 * radius * radius)
      clipCell (projected[j], neighbours[j], cell);

  // Two neighbour edges meeting at a cell corner: that corner is the circumcentre of a
  // Delaunay triangle. Next to a box edge the cell is open: no triangle there.
  std::vector<std::array<int, 3>> triangles;
  const std::size_t count = cell.edges.size ();
  for (std::size_t e = 0; e < count; ++e) {
    const int a = cell.edges[e], b = cell.edges[(e + 1) % count];
    if (a >= 0 && b >= 0 && a != b)
      triangles.push_back ({centre, a, b});
  }
  return triangles;
}

/** \brief The operator of Spectra's shift-invert mode, y = (A - sigma I)^-1 x, by a sparse
 * LDLT factorisation; Spectra sets the shift.
 */
class ShiftInvert
{
public:
  using Scalar = double;

  explicit ShiftInvert (const SparseMatrix& matrix) : matrix_ (matrix) {}

  Eigen::Index
  rows () const
  {
    return matrix_.rows ();
  }
  Eigen::Index
  cols () const
  {
    return matrix_.cols ();
  }

  void
  set_shift (double sigma)
  {
    SparseMatrix identity (matrix_.rows (), matrix_.cols ());
    identity.setIdentity ();
    solver_.compute (matrix_ - sigma * identity);
    factorised_ = solver_.info () == Eigen::Success;
  }

  void
  perform_op (const double* x_in, double* y_out) const
  {
    Eigen::Map<Eigen::VectorXd> (y_out, matrix_.rows ()) =
        solver_.solve (Eigen::Map<const Eigen::VectorXd> (x_in, matrix_.rows ()));
  }

  bool
  factorised () const
  {
    return factorised_;
  }

private:
  const SparseMatrix& matrix_;
  Eigen::SimplicialLDLT<SparseMatrix> solver_;
  bool factorised_ = false;
};

}  // namespace

double
surfaceArea (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles)
{
  double area = 0.0;
  for (const Eigen::Vector3i& t : triangles) {
    const Eigen::Vector3d a = vertices[t[0]].getVector3fMap ().cast<double> (),
                          b = vertices[t[1]].getVector3fMap ().cast<double> (),
                          c = vertices[t[2]].getVector3fMap ().cast<double> ();
    area += 0.5 * (b - a).cross (c - a).norm ();
  }
  return area;
}

bool
meshLaplacian (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
               MeshLaplacian& laplacian, std::string& error)
{
  if (vertices.empty () || vertices.size () > static_cast<std::size_t> (std::numeric_limits<int>::max ())) {
    error = vertices.empty () ? "no vertices" : "too many vertices";
    return false;
  }
  if (triangles.empty ()) {
    error = "no triangles";
    return false;
  }
  error = nonFinitePoint (vertices, "vertex");
  if (!error.empty ())
    return false;
  const int n = static_cast<int> (vertices.size ());
  std::vector<Eigen::Vector3d> points;
  points.reserve (vertices.size ());
  for (const pcl::PointXYZ& vertex : vertices)
    points.push_back (vertex.getVector3fMap ().cast<double> ());

  Triplets stiffness;
  stiffness.reserve (12 * triangles.size ());
  Eigen::VectorXd mass = Eigen::VectorXd::Zero (n);
  std::vector<int> parent (n);
  std::iota (parent.begin (), parent.end (), 0);
  double edge_length_sum = 0.0;
  for (std::size_t f = 0; f < triangles.size (); ++f) {
    const Eigen::Vector3i& triangle = triangles[f];
    const std::string name = "triangle " + std::to_string (f);
    for (int c = 0; c < 3; ++c)
      if (triangle[c] < 0 || triangle[c] >= n) {
        error = name + " has vertex index " + std::to_string (triangle[c]) + " out of range (" + std::to_string (n) +
                " vertices)";
        return false;
      }
    if (triangle[0] == triangle[1] || triangle[1] == triangle[2] || triangle[2] == triangle[0]) {
      error = name + " repeats a vertex";
      return false;
    }
    const double double_area = doubleArea (points[triangle[0]], points[triangle[1]], points[triangle[2]]);
    if (double_area == 0.0) {
      error = name + " has zero area";
      return false;
    }
    addTriangle ({triangle[0], triangle[1], triangle[2]}, points, double_area, 1.0, stiffness, mass);
    for (int c = 0; c < 3; ++c) {
      const int i = triangle[c], j = triangle[(c + 1) % 3];
      edge_length_sum += (points[i] - points[j]).norm ();
      parent[findRoot (parent, i)] = findRoot (parent, j);
    }
  }
  for (int v = 0; v < n; ++v)
    if (mass[v] == 0.0) {
      error = "vertex " + std::to_string (v) + " is in no triangle";
      return false;
    }
  laplacian.stiffness.resize (n, n);
  laplacian.stiffness.setFromTriplets (stiffness.begin (), stiffness.end ());
  laplacian.mass = std::move (mass);
  laplacian.area = surfaceArea (vertices, triangles);
  laplacian.mean_edge_length = edge_length_sum / static_cast<double> (3 * triangles.size ());
  laplacian.component.resize (n);
  for (int v = 0; v < n; ++v)
    laplacian.component[v] = findRoot (parent, v);
  return true;
}

bool
meshLaplacian (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
               Eigen::SparseMatrix<double>& stiffness, Eigen::VectorXd& mass, std::string& error)
{
  MeshLaplacian laplacian;
  if (!meshLaplacian (vertices, triangles, laplacian, error))
    return false;
  stiffness = std::move (laplacian.stiffness);
  mass = std::move (laplacian.mass);
  return true;
}

bool
cloudLaplacian (const pcl::PointCloud<pcl::PointXYZ>& cloud, int neighbours, Eigen::SparseMatrix<double>& stiffness,
                Eigen::VectorXd& mass, std::string& error)
{
  if (cloud.size () < 3 || cloud.size () > static_cast<std::size_t> (std::numeric_limits<int>::max ())) {
    error = cloud.empty () ? "no points" : cloud.size () < 3 ? "fewer than 3 points" : "too many points";
    return false;
  }
  if (neighbours < 2) {
    error = "need at least 2 neighbours per point, not " + std::to_string (neighbours);
    return false;
  }
  error = nonFinitePoint (cloud, "point");
  if (!error.empty ())
    return false;
  const int n = static_cast<int> (cloud.size ());
  const int k = std::min (neighbours, n - 1);
  std::vector<Eigen::Vector3d> points;
  points.reserve (cloud.size ());
  for (const pcl::PointXYZ& point : cloud)
    points.push_back (point.getVector3fMap ().cast<double> ());
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud (cloud.makeShared ());

  // Per point: its triangles, or the point it coincides with (-1: none).
  std::vector<std::vector<std::array<int, 3>>> rings (n);
  std::vector<int> duplicate (n, -1);
#pragma omp parallel for schedule(dynamic, 256)
  for (int i = 0; i < n; ++i) {
    std::vector<int> found;
    std::vector<float> squared_distances;
    tree.nearestKSearch (i, k + 1, found, squared_distances);
    std::vector<int> ring;
    for (std::size_t f = 0; f < found.size () && static_cast<int> (ring.size ()) < k; ++f) {
      if (found[f] == i)
        continue;
      if (squared_distances[f] == 0.0f) {
        duplicate[i] = found[f];
        break;
      }
      ring.push_back (found[f]);
    }
    if (duplicate[i] < 0)
      rings[i] = oneRing (i, ring, points);
  }

  Triplets triplets;
  Eigen::VectorXd lumped = Eigen::VectorXd::Zero (n);
  for (int i = 0; i < n; ++i) {
    if (duplicate[i] >= 0) {
      error = "points " + std::to_string (std::min (i, duplicate[i])) + " and " +
              std::to_string (std::max (i, duplicate[i])) + " coincide";
      return false;
    }
    for (const std::array<int, 3>& triangle : rings[i]) {
      const double double_area = doubleArea (points[triangle[0]], points[triangle[1]], points[triangle[2]]);
      // A triangle is usually found from each of its corners: each finding counts a third.
      if (double_area > 0.0)
        addTriangle (triangle, points, double_area, 1.0 / 3.0, triplets, lumped);
    }
  }
  for (int i = 0; i < n; ++i)
    if (lumped[i] == 0.0) {
      error = "point " + std::to_string (i) + " forms no triangle with its neighbours (all on one line through it)";
      return false;
    }
  stiffness.resize (n, n);
  stiffness.setFromTriplets (triplets.begin (), triplets.end ());
  mass = std::move (lumped);
  return true;
}

bool
computeBasis (const Eigen::SparseMatrix<double>& stiffness, const Eigen::VectorXd& mass, int count,
              LaplacianBasis& basis, std::string& error)
{
  const Eigen::Index n = stiffness.rows ();
  if (n == 0 || stiffness.cols () != n || mass.size () != n) {
    error = "the stiffness matrix (" + std::to_string (n) + " x " + std::to_string (stiffness.cols ()) +
            ") and the mass (" + std::to_string (mass.size ()) + ") must be square and of one size, not empty";
    return false;
  }
  if (count < 1 || count >= n) {
    error = "asked for " + std::to_string (count) + " eigenpairs of " + std::to_string (n) +
            " points: need at least 1 and fewer than the points";
    return false;
  }
  if (!(mass.array () > 0.0).all () || !mass.allFinite ()) {
    error = "the mass must be positive and finite at every point";
    return false;
  }
  const double norm = stiffness.norm ();
  if (!std::isfinite (norm)) {
    error = "the stiffness matrix has a non-finite entry";
    return false;
  }
  const SparseMatrix transpose = stiffness.transpose ();
  if ((stiffness - transpose).norm () > 1e-10 * norm) {
    error = "the stiffness matrix is not symmetric";
    return false;
  }

  const Eigen::VectorXd scale = mass.cwiseSqrt ().cwiseInverse ();
  const SparseMatrix reduced = scale.asDiagonal () * stiffness * scale.asDiagonal ();
  // Below 0 by a small fraction of the operator's scale: A - sigma I stays positive
  // definite with the zero eigenvalue included, and well conditioned enough for LDLT.
  const double sigma = -1e-6 * reduced.diagonal ().cwiseAbs ().mean ();
  ShiftInvert op (reduced);
  LaplacianBasis result;
  try {
    const Eigen::Index ncv = std::min<Eigen::Index> (n, std::max (2 * count + 1, 20));
    Spectra::SymEigsShiftSolver<ShiftInvert> solver (op, count, ncv, sigma);
    if (!op.factorised ()) {
      error = "the sparse LDLT factorisation of the shifted operator failed";
      return false;
    }
    solver.init ();
    solver.compute (Spectra::SortRule::LargestMagn, 1000, 1e-10, Spectra::SortRule::SmallestAlge);
    if (solver.info () != Spectra::CompInfo::Successful) {
      error = "the eigensolver did not converge for " + std::to_string (count) + " eigenpairs";
      return false;
    }
    result.eigenvectors = scale.asDiagonal () * solver.eigenvectors ();
    result.eigenvalues = solver.eigenvalues ();
    result.mass = mass;
  }
  catch (const std::exception& exception) {
    // Spectra reports numerical breakdowns by throwing.
    error = std::string ("the eigensolver failed: ") + exception.what ();
    return false;
  }
  basis = std::move (result);
  return true;
}

bool
computeShapeBasis (const pcl::PointCloud<pcl::PointXYZ>& vertices, const std::vector<Eigen::Vector3i>& triangles,
                   int count, LaplacianBasis& basis, std::string& error)
{
  SparseMatrix stiffness;
  Eigen::VectorXd mass;
  const bool built = triangles.empty () ? cloudLaplacian (vertices, 30, stiffness, mass, error)
                                        : meshLaplacian (vertices, triangles, stiffness, mass, error);
  return built && computeBasis (stiffness, mass, count, basis, error);
}

bool
computeFileBasis (const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& vertices, int count,
                  LaplacianBasis& basis, bool& used_mesh, std::string& error)
{
  std::vector<Eigen::Vector3i> triangles;
  if (lowercaseExtension (path) == ".off") {
    pcl::PointCloud<pcl::PointXYZ> mesh_vertices;
    std::string no_faces;
    // Without (usable) faces an OFF file is a point cloud, as loadShape reads it.
    if (!loadMesh (path, mesh_vertices, triangles, no_faces))
      triangles.clear ();
  }
  if (!computeShapeBasis (vertices, triangles, count, basis, error)) {
    error = path + ": " + error;
    return false;
  }
  used_mesh = !triangles.empty ();
  return true;
}

}  // namespace symmatch
}  // namespace pcl
