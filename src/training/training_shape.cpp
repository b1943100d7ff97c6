#include <pcl/symmatch/training/training_shape.h>

#include <pcl/common/point_tests.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace pcl {
namespace symmatch {

namespace {

/** The first entry of rows that is not a vertex index of a cloud of n vertices, or -1. */
int
badRow (const std::vector<int>& rows, int n)
{
  for (std::size_t i = 0; i < rows.size (); ++i)
    if (rows[i] < 0 || rows[i] >= n)
      return int (i);
  return -1;
}

}  // namespace

bool
makeTrainingShape (const DatasetShape& shape, TrainingShape& out, std::string& error)
{
  const std::string where = "shape '" + shape.name + "': ";
  const int n = int (shape.vertices.size ());
  if (n == 0) {
    error = where + "no vertices";
    return false;
  }
  for (int v = 0; v < n; ++v)
    if (!pcl::isFinite (shape.vertices[v])) {
      error = where + "vertex " + std::to_string (v) + " is not finite";
      return false;
    }
  if (shape.rows.empty ()) {
    error = where + "no ground-truth rows";
    return false;
  }
  if (!shape.symmetry_rows.empty () && shape.symmetry_rows.size () != shape.rows.size ()) {
    error = where + std::to_string (shape.symmetry_rows.size ()) + " symmetry rows for " +
            std::to_string (shape.rows.size ()) + " rows";
    return false;
  }
  for (const auto* rows : {&shape.rows, &shape.symmetry_rows}) {
    const int bad = badRow (*rows, n);
    if (bad >= 0) {
      error = where + (rows == &shape.rows ? "row " : "symmetry row ") + std::to_string (bad) + " names vertex " +
              std::to_string ((*rows)[bad]) + " of " + std::to_string (n);
      return false;
    }
  }

  std::vector<int> row_of_vertex = rowOfVertex (shape);

  // Each vertex's nearest other vertices, asked for one more than kept since the vertex
  // itself (or a coincident one) is among the found; sorted again so ties go to the lower index.
  const int kept = training_shape_neighbours, asked = std::min (kept + 1, n);
  std::vector<int> neighbours (std::size_t (n) * std::size_t (kept), -1);
  pcl::PointCloud<pcl::PointXYZ>::Ptr vertices (new pcl::PointCloud<pcl::PointXYZ> (shape.vertices));
  pcl::KdTreeFLANN<pcl::PointXYZ> vertex_tree;
  vertex_tree.setInputCloud (vertices);
  std::vector<int> found, order;
  std::vector<float> squared;
  for (int v = 0; v < n; ++v) {
    vertex_tree.nearestKSearch (shape.vertices[v], asked, found, squared);
    order.resize (found.size ());
    std::iota (order.begin (), order.end (), 0);
    std::sort (order.begin (), order.end (),
               [&] (int a, int b) { return squared[a] != squared[b] ? squared[a] < squared[b] : found[a] < found[b]; });
    int* list = &neighbours[std::size_t (v) * std::size_t (kept)];
    int filled = 0;
    for (int f : order)
      if (found[f] != v && filled < kept)
        list[filled++] = found[f];
  }

  out.name = shape.name;
  out.vertices = shape.vertices;
  out.triangles = shape.triangles;
  out.row_of_vertex = std::move (row_of_vertex);
  out.row_vertex = shape.rows;
  out.neighbours = std::move (neighbours);
  out.symmetric_vertex.clear ();
  if (!shape.symmetry_rows.empty ()) {
    out.symmetric_vertex.resize (std::size_t (n));
    for (int v = 0; v < n; ++v)
      out.symmetric_vertex[v] = shape.symmetry_rows[out.row_of_vertex[v]];
  }
  return true;
}

void
orientTrainingShapes (std::vector<TrainingShape>& shapes)
{
  if (shapes.empty ())
    return;
  const auto centredRows = [] (const TrainingShape& shape) {
    Eigen::MatrixXd rows (Eigen::Index (shape.row_vertex.size ()), 3);
    for (std::size_t r = 0; r < shape.row_vertex.size (); ++r)
      rows.row (Eigen::Index (r)) = shape.vertices[std::size_t (shape.row_vertex[r])].getVector3fMap ().cast<double> ();
    return Eigen::MatrixXd (rows.rowwise () - rows.colwise ().mean ());
  };
  const Eigen::MatrixXd target = centredRows (shapes[0]);
  shapes[0].orientation.setIdentity ();
  for (std::size_t s = 1; s < shapes.size (); ++s) {
    if (shapes[s].row_vertex.size () != shapes[0].row_vertex.size ())
      continue;
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd (centredRows (shapes[s]).transpose () * target,
                                                 Eigen::ComputeFullU | Eigen::ComputeFullV);
    // A reflection fits a mirrored pose better, and would swap left and right: proper only.
    Eigen::Vector3d signs (1.0, 1.0, (svd.matrixV () * svd.matrixU ().transpose ()).determinant () < 0 ? -1.0 : 1.0);
    shapes[s].orientation = svd.matrixV () * signs.asDiagonal () * svd.matrixU ().transpose ();
  }
}

}  // namespace symmatch
}  // namespace pcl
