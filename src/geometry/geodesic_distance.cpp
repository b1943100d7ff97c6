#include <pcl/symmatch/geometry/geodesic_distance.h>
#include <pcl/symmatch/geometry/laplace_beltrami.h>

#include <limits>
#include <utility>

namespace pcl {
namespace symmatch {

GeodesicDistance::GeodesicDistance (const pcl::PointCloud<pcl::PointXYZ>& vertices,
                                    const std::vector<Eigen::Vector3i>& triangles)
{
  MeshLaplacian laplacian;
  if (!meshLaplacian (vertices, triangles, laplacian, error_))
    return;
  area_ = laplacian.area;
  component_ = std::move (laplacian.component);
  triangles_ = triangles;
  points_.reserve (vertices.size ());
  for (const pcl::PointXYZ& vertex : vertices)
    points_.push_back (vertex.getVector3fMap ().cast<double> ());

  const int n = static_cast<int> (vertices.size ());
  SparseMatrix mass_matrix (n, n);
  mass_matrix.reserve (Eigen::VectorXi::Ones (n));
  for (int v = 0; v < n; ++v)
    mass_matrix.insert (v, v) = laplacian.mass[v];
  const double time = laplacian.mean_edge_length * laplacian.mean_edge_length;
  heat_.compute (mass_matrix + time * laplacian.stiffness);
  poisson_.compute (laplacian.stiffness + 1e-8 * mass_matrix);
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
