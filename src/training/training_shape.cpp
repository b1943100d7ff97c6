#include <pcl/symmatch/training/training_shape.h>

#include <pcl/common/point_tests.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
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

/** The mean distance from a vertex of cloud to its nearest other one (0 for fewer than two),
 * tree being over cloud.
 */
double
meanNearestDistance (const pcl::PointCloud<pcl::PointXYZ>& cloud, const pcl::KdTreeFLANN<pcl::PointXYZ>& tree)
{
  std::vector<int> found (2);
  std::vector<float> squared (2);
  double sum = 0;
  std::size_t counted = 0;
  for (const auto& point : cloud)
    if (tree.nearestKSearch (point, 2, found, squared) == 2) {
      sum += std::sqrt (double (squared[1]));
      ++counted;
    }
  return counted == 0 ? 0.0 : sum / double (counted);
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

std::vector<int>
mirrorNearestSymmetry (const TrainingShape& shape, const Eigen::Matrix3d& rotation)
{
  const std::size_t n = shape.vertices.size ();
  std::vector<int> symmetric (n, -1);
  if (n == 0)
    return symmetric;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero ();
  for (const auto& p : shape.vertices)
    centroid += rotation * p.getVector3fMap ().cast<double> ();
  centroid /= double (n);
  pcl::PointCloud<pcl::PointXYZ>::Ptr turned (new pcl::PointCloud<pcl::PointXYZ>);
  turned->resize (n);
  for (std::size_t v = 0; v < n; ++v)
    (*turned)[v].getVector3fMap () =
        (rotation * shape.vertices[v].getVector3fMap ().cast<double> () - centroid).cast<float> ();

  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud (turned);
  // The mean distance to the nearest other vertex sets how far an image may be from its vertex.
  const double limit = 2.0 * meanNearestDistance (*turned, tree);
  std::vector<int> found (1);
  std::vector<float> squared (1);
  std::vector<int> image_nearest (n);
  std::vector<double> image_distance (n);
  for (std::size_t v = 0; v < n; ++v) {
    pcl::PointXYZ image = (*turned)[v];
    image.x = -image.x;
    tree.nearestKSearch (image, 1, found, squared);
    image_nearest[v] = found[0];
    image_distance[v] = std::sqrt (double (squared[0]));
  }
  for (std::size_t v = 0; v < n; ++v) {
    const int u = image_nearest[v];
    if (image_nearest[std::size_t (u)] == int (v) && image_distance[v] <= limit)
      symmetric[v] = u;
  }
  return symmetric;
}

std::vector<std::vector<std::size_t>>
datasetMembers (const std::vector<TrainingShape>& shapes)
{
  std::vector<std::vector<std::size_t>> members;
  std::vector<int> datasets;
  for (std::size_t s = 0; s < shapes.size (); ++s) {
    const std::size_t d =
        std::size_t (std::find (datasets.begin (), datasets.end (), shapes[s].dataset) - datasets.begin ());
    if (d == datasets.size ()) {
      datasets.push_back (shapes[s].dataset);
      members.emplace_back ();
    }
    members[d].push_back (s);
  }
  return members;
}

namespace {

/** \brief voteMirrorSymmetry on the shapes of one dataset, at positions members. */
void
voteDatasetMirrorSymmetry (std::vector<TrainingShape>& all, const std::vector<std::size_t>& members, bool oriented)
{
  const TrainingShape& reference = all[members[0]];
  const std::size_t rows = reference.row_vertex.size ();
  // votes[r]: the rows the shapes' own symmetries give row r.
  std::vector<std::vector<int>> votes (rows);
  std::vector<std::vector<int>> own (members.size ());
  std::size_t voters = 0;
  for (std::size_t s = 0; s < members.size (); ++s) {
    const TrainingShape& shape = all[members[s]];
    own[s] = mirrorNearestSymmetry (shape, oriented ? shape.orientation : Eigen::Matrix3d::Identity ());
    if (shape.row_vertex.size () != rows)
      continue;
    ++voters;
    for (std::size_t r = 0; r < rows; ++r) {
      const int partner = own[s][std::size_t (shape.row_vertex[r])];
      if (partner >= 0)
        votes[r].push_back (shape.row_of_vertex[std::size_t (partner)]);
    }
  }
  const auto at = [&] (int row) {
    return reference.vertices[std::size_t (reference.row_vertex[std::size_t (row)])].getVector3fMap ();
  };
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud (
      pcl::PointCloud<pcl::PointXYZ>::ConstPtr (new pcl::PointCloud<pcl::PointXYZ> (reference.vertices)));
  const float radius = float (2.0 * meanNearestDistance (reference.vertices, tree));
  std::vector<int> symmetric_row (rows, -1);
  for (std::size_t r = 0; r < rows; ++r) {
    const std::vector<int>& candidates = votes[r];
    double best_sum = std::numeric_limits<double>::infinity ();
    int medoid = -1;
    for (int c : candidates) {
      double sum = 0;
      for (int d : candidates)
        sum += double ((at (c) - at (d)).norm ());
      if (sum < best_sum) {
        best_sum = sum;
        medoid = c;
      }
    }
    if (medoid < 0)
      continue;
    const auto near = std::count_if (candidates.begin (), candidates.end (),
                                     [&] (int d) { return (at (medoid) - at (d)).norm () <= radius; });
    // A majority of the votes cast, and enough of them that a few poses alone do not decide.
    if (2 * std::size_t (near) > candidates.size () && 10 * std::size_t (near) >= voters)
      symmetric_row[r] = medoid;
  }
  // A symmetry is its own inverse: a row without agreed votes takes the row that chose it.
  for (std::size_t r = 0; r < rows; ++r) {
    const int partner = symmetric_row[r];
    if (partner >= 0 && symmetric_row[std::size_t (partner)] < 0)
      symmetric_row[std::size_t (partner)] = int (r);
  }
  for (std::size_t s = 0; s < members.size (); ++s) {
    TrainingShape& shape = all[members[s]];
    if (shape.row_vertex.size () != rows) {
      shape.symmetric_vertex = std::move (own[s]);
      continue;
    }
    shape.symmetric_vertex.assign (shape.vertices.size (), -1);
    for (std::size_t v = 0; v < shape.vertices.size (); ++v) {
      const int row = symmetric_row[std::size_t (shape.row_of_vertex[v])];
      if (row >= 0)
        shape.symmetric_vertex[v] = shape.row_vertex[std::size_t (row)];
    }
  }
}

/** \brief orientTrainingShapes on the shapes of one dataset, at positions members. */
void
orientDataset (std::vector<TrainingShape>& shapes, const std::vector<std::size_t>& members)
{
  const auto centredRows = [] (const TrainingShape& shape) {
    Eigen::MatrixXd rows (Eigen::Index (shape.row_vertex.size ()), 3);
    for (std::size_t r = 0; r < shape.row_vertex.size (); ++r)
      rows.row (Eigen::Index (r)) = shape.vertices[std::size_t (shape.row_vertex[r])].getVector3fMap ().cast<double> ();
    return Eigen::MatrixXd (rows.rowwise () - rows.colwise ().mean ());
  };
  TrainingShape& first = shapes[members[0]];
  const Eigen::MatrixXd target = centredRows (first);
  first.orientation.setIdentity ();
  for (std::size_t s = 1; s < members.size (); ++s) {
    TrainingShape& shape = shapes[members[s]];
    if (shape.row_vertex.size () != first.row_vertex.size ())
      continue;
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd (centredRows (shape).transpose () * target,
                                                 Eigen::ComputeFullU | Eigen::ComputeFullV);
    // A reflection fits a mirrored pose better, and would swap left and right: proper only.
    Eigen::Vector3d signs (1.0, 1.0, (svd.matrixV () * svd.matrixU ().transpose ()).determinant () < 0 ? -1.0 : 1.0);
    shape.orientation = svd.matrixV () * signs.asDiagonal () * svd.matrixU ().transpose ();
  }
}

}  // namespace

void
voteMirrorSymmetry (std::vector<TrainingShape>& shapes, bool oriented)
{
  for (const std::vector<std::size_t>& members : datasetMembers (shapes))
    voteDatasetMirrorSymmetry (shapes, members, oriented);
}

void
orientTrainingShapes (std::vector<TrainingShape>& shapes)
{
  for (const std::vector<std::size_t>& members : datasetMembers (shapes))
    orientDataset (shapes, members);
}

}  // namespace symmatch
}  // namespace pcl
