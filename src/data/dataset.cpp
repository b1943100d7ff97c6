#include "common/file_extension.h"
#include "common/random.h"
#include <pcl/symmatch/data/dataset.h>
#include <pcl/symmatch/shape_io.h>

#include <pcl/common/point_tests.h>
#include <pcl/kdtree/kdtree_flann.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <limits>
#include <system_error>

namespace pcl {
namespace symmatch {

namespace {

namespace fs = std::filesystem;

bool
isOffFile (const fs::directory_entry& entry)
{
  std::error_code code;
  if (!entry.is_regular_file (code))
    return false;
  return lowercaseExtension (entry.path ()) == ".off";
}

std::string
offPath (const DatasetDescription& d, std::size_t index)
{
  return (fs::path (d.folder) / "off" / (d.shapes[index] + ".off")).string ();
}

std::string
rowsPath (const DatasetDescription& d, std::size_t index, const char* suffix)
{
  return (fs::path (d.folder) / "corres" / (d.shapes[index] + suffix)).string ();
}

/** The folder, name and sorted shape names; the rest of d is left to the caller. */
bool
listShapes (const std::string& folder, const std::string& name, DatasetDescription& d, std::string& error)
{
  std::error_code code;
  const fs::path off = fs::path (folder) / "off";
  if (!fs::is_directory (folder, code)) {
    error = "dataset folder " + folder + " does not exist";
    return false;
  }
  if (!fs::is_directory (off, code)) {
    error = "dataset folder " + folder + " has no off/ folder";
    return false;
  }
  d.name = name;
  d.folder = folder;
  d.shapes.clear ();
  for (fs::directory_iterator it (off, code), end; !code && it != end; it.increment (code))
    if (isOffFile (*it))
      d.shapes.push_back (it->path ().stem ().string ());
  if (code) {
    error = "cannot list " + off.string () + ": " + code.message ();
    return false;
  }
  if (d.shapes.empty ()) {
    error = "no .off files in " + off.string ();
    return false;
  }
  std::sort (d.shapes.begin (), d.shapes.end ());
  return true;
}

/** Positions [0, n - test_count) train, the rest test. */
void
splitLast (DatasetDescription& d, std::size_t test_count)
{
  d.train.clear ();
  d.test.clear ();
  for (std::size_t i = 0; i < d.shapes.size (); ++i)
    (i + test_count < d.shapes.size () ? d.train : d.test).push_back (i);
}

/** Checks the ground-truth files d's kind needs and sets row_count. */
bool
checkFiles (DatasetDescription& d, std::string& error)
{
  std::error_code code;
  const auto present = [&] (std::size_t i, const char* suffix) {
    const std::string path = rowsPath (d, i, suffix);
    if (fs::is_regular_file (path, code))
      return true;
    error = "shape " + d.shapes[i] + " has no row file " + path;
    return false;
  };
  if (!d.same_vertex_order)
    for (std::size_t i = 0; i < d.shapes.size (); ++i)
      if (!present (i, ".vts") || (d.has_symmetry && !present (i, ".sym.vts")))
        return false;
  if (d.same_vertex_order) {
    pcl::PointCloud<pcl::PointXYZ> first;
    if (!loadShape (offPath (d, 0), first, error))
      return false;
    d.row_count = first.size ();
  }
  else {
    std::vector<int> rows;
    const std::string path = rowsPath (d, 0, ".vts");
    if (!loadIndexMap (path, rows, error)) {
      error = path + ": " + error;
      return false;
    }
    d.row_count = rows.size ();
  }
  return true;
}

/** Reads 1-based rows and checks them against the mesh; rows becomes 0-based. */
bool
loadRows (const std::string& path, std::size_t vertex_count, std::size_t row_count, std::vector<int>& rows,
          std::string& error)
{
  std::vector<int> read;
  if (!loadIndexMap (path, read, error)) {
    error = path + ": " + error;
    return false;
  }
  if (read.size () != row_count) {
    error = path + " has " + std::to_string (read.size ()) + " rows, expected " + std::to_string (row_count);
    return false;
  }
  for (std::size_t i = 0; i < read.size (); ++i) {
    if (read[i] < 1 || std::size_t (read[i]) > vertex_count) {
      error = path + ": row " + std::to_string (i + 1) + " names vertex " + std::to_string (read[i]) +
              " (1-based), but the mesh has " + std::to_string (vertex_count);
      return false;
    }
    --read[i];
  }
  rows.swap (read);
  return true;
}

}  // namespace

bool
describeDataset (const std::string& root, const std::string& name, DatasetDescription& out, std::string& error)
{
  const bool faust = name == "faust_r" || name == "faust_a";
  if (!faust && name != "scape_a") {
    error = "unknown dataset '" + name + "' (expected faust_r, faust_a or scape_a)";
    return false;
  }
  DatasetDescription d;
  if (!listShapes ((fs::path (root) / name).string (), name, d, error))
    return false;
  const std::size_t expected = faust ? 100 : 71;
  if (d.shapes.size () != expected) {
    error = name + " has " + std::to_string (d.shapes.size ()) + " shapes in " + d.folder + "/off, expected " +
            std::to_string (expected);
    return false;
  }
  splitLast (d, faust ? 20 : 12);
  d.same_vertex_order = name != "faust_r";
  d.has_symmetry = name == "faust_r";
  if (!faust) {
    // SCAPE: head at +x, left/right along z, face and toes towards -y; this proper rotation
    // takes them to FAUST's +y up, x left/right, +z front (doc/evaluation.md, "Datasets").
    d.to_library_frame << 0, 0, -1, 1, 0, 0, 0, -1, 0;
  }
  if (!checkFiles (d, error))
    return false;
  out = std::move (d);
  return true;
}

bool
describeDatasetFolder (const std::string& folder, DatasetDescription& out, std::string& error)
{
  DatasetDescription d;
  fs::path path (folder);
  if (!path.has_filename ())
    path = path.parent_path ();  // "data/mine/" names "mine"
  if (!listShapes (folder, path.filename ().string (), d, error))
    return false;
  splitLast (d, d.shapes.size () / 5);
  std::error_code code;
  d.same_vertex_order = !fs::is_directory (fs::path (folder) / "corres", code);
  if (!d.same_vertex_order) {
    std::size_t with_symmetry = 0, without = d.shapes.size ();
    for (std::size_t i = 0; i < d.shapes.size (); ++i)
      if (fs::is_regular_file (rowsPath (d, i, ".sym.vts"), code))
        ++with_symmetry;
      else if (without == d.shapes.size ())
        without = i;
    if (with_symmetry != 0 && with_symmetry != d.shapes.size ()) {
      error = "only " + std::to_string (with_symmetry) + " of " + std::to_string (d.shapes.size ()) + " shapes in " +
              folder + " have a .sym.vts file (" + d.shapes[without] + " has none)";
      return false;
    }
    d.has_symmetry = with_symmetry != 0;
  }
  if (!checkFiles (d, error))
    return false;
  out = std::move (d);
  return true;
}

bool
loadDatasetShape (const DatasetDescription& dataset, std::size_t index, DatasetShape& out, std::string& error)
{
  if (index >= dataset.shapes.size ()) {
    error = "shape " + std::to_string (index) + " is beyond the " + std::to_string (dataset.shapes.size ()) +
            " shapes of " + dataset.name;
    return false;
  }
  DatasetShape shape;
  shape.name = dataset.shapes[index];
  const std::string path = offPath (dataset, index);
  if (!loadMesh (path, shape.vertices, shape.triangles, error))
    return false;
  for (auto& point : shape.vertices)
    point.getVector3fMap () = dataset.to_library_frame * point.getVector3fMap ();
  const std::size_t n = shape.vertices.size ();
  if (dataset.same_vertex_order) {
    if (n != dataset.row_count) {
      error = path + " has " + std::to_string (n) + " vertices, but the shapes of " + dataset.name +
              " share one vertex order of " + std::to_string (dataset.row_count);
      return false;
    }
    shape.rows.resize (n);
    for (std::size_t i = 0; i < n; ++i)
      shape.rows[i] = int (i);
  }
  else if (!loadRows (rowsPath (dataset, index, ".vts"), n, dataset.row_count, shape.rows, error))
    return false;
  if (dataset.has_symmetry &&
      !loadRows (rowsPath (dataset, index, ".sym.vts"), n, dataset.row_count, shape.symmetry_rows, error))
    return false;
  out = std::move (shape);
  return true;
}

std::vector<std::pair<int, int>>
groundTruthPairs (const DatasetShape& a, const DatasetShape& b)
{
  std::vector<std::pair<int, int>> pairs;
  if (a.rows.size () != b.rows.size ())
    return pairs;
  pairs.reserve (a.rows.size ());
  for (std::size_t i = 0; i < a.rows.size (); ++i)
    pairs.emplace_back (a.rows[i], b.rows[i]);
  return pairs;
}

std::vector<std::pair<int, int>>
symmetryPairs (const DatasetShape& shape)
{
  std::vector<std::pair<int, int>> pairs;
  if (shape.symmetry_rows.size () != shape.rows.size ())
    return pairs;
  pairs.reserve (shape.rows.size ());
  for (std::size_t i = 0; i < shape.rows.size (); ++i)
    pairs.emplace_back (shape.rows[i], shape.symmetry_rows[i]);
  return pairs;
}

std::vector<int>
rowOfVertex (const DatasetShape& shape)
{
  const int n = int (shape.vertices.size ());
  if (shape.rows.empty () ||
      std::any_of (shape.rows.begin (), shape.rows.end (), [n] (int vertex) { return vertex < 0 || vertex >= n; }))
    return {};
  for (const auto& point : shape.vertices)
    if (!pcl::isFinite (point))
      return {};
  // Several rows may name one vertex (many-to-one maps): a vertex takes the lowest of them,
  // and the tree holds each row vertex once, in the order of its lowest row, so that the
  // lowest tree index among equally near ones is the lowest row.
  std::vector<int> first_row (std::size_t (n), -1);
  std::vector<int> tree_rows;
  pcl::PointCloud<pcl::PointXYZ>::Ptr row_points (new pcl::PointCloud<pcl::PointXYZ>);
  for (int i = 0; i < int (shape.rows.size ()); ++i)
    if (first_row[shape.rows[i]] < 0) {
      first_row[shape.rows[i]] = i;
      tree_rows.push_back (i);
      row_points->push_back (shape.vertices[shape.rows[i]]);
    }
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud (row_points);

  std::vector<int> row_of_vertex (static_cast<std::size_t> (n));
  const int tree_size = int (tree_rows.size ());
  std::vector<int> found;
  std::vector<float> squared;
  for (int v = 0; v < n; ++v) {
    if (first_row[v] >= 0) {
      row_of_vertex[v] = first_row[v];
      continue;
    }
    // Grow k until the farthest found is farther than the nearest, so every tie is seen.
    for (int k = std::min (4, tree_size);; k = std::min (2 * k, tree_size)) {
      tree.nearestKSearch (shape.vertices[v], k, found, squared);
      if (squared.back () > squared.front () || k == tree_size)
        break;
    }
    int best = found.front ();
    for (std::size_t f = 1; f < found.size () && squared[f] == squared.front (); ++f)
      best = std::min (best, found[f]);
    row_of_vertex[v] = tree_rows[best];
  }
  return row_of_vertex;
}

std::vector<std::pair<std::size_t, std::size_t>>
testPairs (const DatasetDescription& dataset)
{
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (const std::size_t i : dataset.test)
    for (const std::size_t j : dataset.test)
      if (i != j)
        pairs.emplace_back (i, j);
  return pairs;
}

void
addGaussianNoise (pcl::PointCloud<pcl::PointXYZ>& cloud, double sigma, std::uint64_t seed)
{
  Random random (seed);
  // One fixed order (point by point, x y z) keeps the stream, and so the cloud, reproducible.
  for (auto& point : cloud) {
    point.x = float (point.x + sigma * random.normal ());
    point.y = float (point.y + sigma * random.normal ());
    point.z = float (point.z + sigma * random.normal ());
  }
}

double
faustNoiseSigma (const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  if (cloud.empty ())
    return 0;
  float low = std::numeric_limits<float>::max ();
  float high = std::numeric_limits<float>::lowest ();
  for (const auto& point : cloud) {
    low = std::min (low, point.y);
    high = std::max (high, point.y);
  }
  return 0.01 / 1.7 * double (high - low);
}

}  // namespace symmatch
}  // namespace pcl
