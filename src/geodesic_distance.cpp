#include <pcl/symmatch/geodesic_distance.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace pcl {
namespace symmatch {

namespace {

/** \brief The representative of a vertex's component (union-find with path halving). */
int
findRoot (std::vector<int>& parent, int vertex)
{
  while (parent[vertex] != vertex)
    vertex = parent[vertex] = parent[parent[vertex]];
  return vertex;
}

}  // namespace

GeodesicDistance::GeodesicDistance (const pcl::PointCloud<pcl::PointXYZ>& vertices,
                                    const std::vector<Eigen::Vector3i>& triangles)
{
  const int n = static_cast<int> (vertices.size ());
  if (vertices.empty () || vertices.size () > static_cast<std::size_t> (std::numeric_limits<int>::max ())) {
    error_ = vertices.empty () ? "no vertices" : "too many vertices";
    return;
  }
  if (triangles.empty ()) {
    error_ = "no triangles";
    return;
  }
  points_.reserve (vertices.size ());
  for (std::size_t i = 0; i < vertices.size (); ++i) {
    if (!std::isfinite (vertices[i].x) || !std::isfinite (vertices[i].y) || !std::isfinite (vertices[i].z)) {
      error_ = "vertex " + std::to_string (i) + " has a non-finite coordinate";
      return;
    }
    points_.push_back (vertices[i].getVector3fMap ().cast<double> ());
  }

  std::vector<Eigen::Triplet<double>> stiffness;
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
        error_ = name + " has vertex index " + std::to_string (triangle[c]) + " out of range (" + std::to_string (n) +
                 " vertices)";
        return;
      }
    if (triangle[0] == triangle[1] || triangle[1] == triangle[2] || triangle[2] == triangle[0]) {
      error_ = name + " repeats a vertex";
      return;
    }
    const Eigen::Vector3d normal =
        (points_[triangle[1]] - points_[triangle[0]]).cross (points_[triangle[2]] - points_[triangle[0]]);
    const double double_area = normal.norm ();
    // A relative threshold: a sliver this thin would make its cotangents meaningless.
    const double longest = std::max ({(points_[triangle[1]] - points_[triangle[0]]).squaredNorm (),
                                      (points_[triangle[2]] - points_[triangle[1]]).squaredNorm (),
                                      (points_[triangle[0]] - points_[triangle[2]]).squaredNorm ()});
    if (!(double_area > 1e-12 * longest)) {
      error_ = name + " has zero area";
      return;
    }
    area_ += 0.5 * double_area;
    for (int c = 0; c < 3; ++c) {
      // The angle at corner c weighs the opposite edge (i, j) by cot / 2.
      const int i = triangle[(c + 1) % 3], j = triangle[(c + 2) % 3], k = triangle[c];
      const Eigen::Vector3d a = points_[i] - points_[k], b = points_[j] - points_[k];
      const double weight = 0.5 * a.dot (b) / double_area;
      stiffness.emplace_back (i, j, -weight);
      stiffness.emplace_back (j, i, -weight);
      stiffness.emplace_back (i, i, weight);
      stiffness.emplace_back (j, j, weight);
      mass[k] += double_area / 6.0;
      edge_length_sum += (points_[i] - points_[j]).norm ();
      parent[findRoot (parent, i)] = findRoot (parent, j);
    }
  }
  for (int v = 0; v < n; ++v)
    if (mass[v] == 0.0) {
      error_ = "vertex " + std::to_string (v) + " is in no triangle";
      return;
    }
  component_.resize (n);
  for (int v = 0; v < n; ++v)
    component_[v] = findRoot (parent, v);
  triangles_ = triangles;

  SparseMatrix stiffness_matrix (n, n), mass_matrix (n, n);
  stiffness_matrix.setFromTriplets (stiffness.begin (), stiffness.end ());
  mass_matrix.reserve (Eigen::VectorXi::Ones (n));
  for (int v = 0; v < n; ++v)
    mass_matrix.insert (v, v) = mass[v];
  // The mean over the triangles' edges: the mean edge length of a closed mesh.
  const double mean_edge = edge_length_sum / static_cast<double> (3 * triangles.size ());
  const double time = mean_edge * mean_edge;
  heat_.compute (mass_matrix + time * stiffness_matrix);
  poisson_.compute (stiffness_matrix + 1e-8 * mass_matrix);
  if (heat_.info () != Eigen::Success || poisson_.info () != Eigen::Success) {
    error_ = "the sparse Cholesky factorisation failed";
    return;
  }
  valid_ = true;
}

Eigen::VectorXd
GeodesicDistance::solveSource (int source) const
{
  const int n = static_cast<int> (points_.size ());
  Eigen::VectorXd impulse = Eigen::VectorXd::Zero (n);
  impulse[source] = 1.0;
  const Eigen::VectorXd heat = heat_.solve (impulse);

  // b_i = sum over triangles of area * X . grad (hat function i), with X the unit field
  // against the heat gradient; the Poisson solve K phi = b then fits grad phi to X.
  Eigen::VectorXd divergence = Eigen::VectorXd::Zero (n);
  for (const Eigen::Vector3i& triangle : triangles_) {
    const Eigen::Vector3d normal =
        (points_[triangle[1]] - points_[triangle[0]]).cross (points_[triangle[2]] - points_[triangle[0]]);
    Eigen::Vector3d rotated[3];  // normal x opposite edge: the hat gradients times 2 * area^2
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero ();
    for (int c = 0; c < 3; ++c) {
      rotated[c] = normal.cross (points_[triangle[(c + 2) % 3]] - points_[triangle[(c + 1) % 3]]);
      gradient += heat[triangle[c]] * rotated[c];
    }
    const double length = gradient.norm ();
    // No heat gradient (another component, or underflow): the triangle adds nothing.
    if (!(length > 0.0))
      continue;
    const Eigen::Vector3d field = -gradient / length;
    const double scale = 0.5 / normal.norm ();  // area * (n x e) / |n|^2 = (n x e) / (2 |n|)
    for (int c = 0; c < 3; ++c)
      divergence[triangle[c]] += scale * field.dot (rotated[c]);
  }
  Eigen::VectorXd distance = poisson_.solve (divergence);
  distance.array () -= distance[source];
  for (int v = 0; v < n; ++v)
    if (component_[v] != component_[source])
      distance[v] = std::numeric_limits<double>::infinity ();
  return distance;
}

bool
GeodesicDistance::compute (const std::vector<int>& sources, Eigen::MatrixXf& distances) const
{
  if (!valid_)
    return false;
  const int n = static_cast<int> (points_.size ());
  for (int source : sources)
    if (source < 0 || source >= n)
      return false;
  Eigen::MatrixXf result (static_cast<Eigen::Index> (sources.size ()), n);
  const int count = static_cast<int> (sources.size ());
#pragma omp parallel for schedule(dynamic)
  for (int s = 0; s < count; ++s)
    result.row (s) = solveSource (sources[s]).cast<float> ().transpose ();
  distances = std::move (result);
  return true;
}

}  // namespace symmatch
}  // namespace pcl
