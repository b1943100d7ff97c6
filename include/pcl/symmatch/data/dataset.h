#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief A benchmark dataset as the library sees it: which meshes, which of them train and
 * test, how their ground truth is given, and the rotation to the library's axis convention
 * (y up, x the left/right axis that the symmetry flip reflects). doc/evaluation.md,
 * "Datasets", describes the layouts on disk.
 * \ingroup symmatch
 */
struct DatasetDescription
{
  std::string name;
  /** \brief The dataset's folder, holding off/ and, for remeshed data, corres/. */
  std::string folder;
  /** \brief The shape names (file names in off/ without ".off"), sorted. */
  std::vector<std::string> shapes;
  /** \brief Positions in shapes, ascending. */
  std::vector<std::size_t> train;
  std::vector<std::size_t> test;
  /** \brief True when all shapes share one vertex order (ground truth = identity); false
   * when each shape has its rows in corres/<name>.vts.
   */
  bool same_vertex_order = true;
  /** \brief True when every shape has symmetry rows in corres/<name>.sym.vts. */
  bool has_symmetry = false;
  /** \brief Rows per shape, the same for all shapes: the vertex count for same-order data
   * (read from the first shape), the length of the first shape's .vts file otherwise.
   */
  std::size_t row_count = 0;
  /** \brief Applied to every vertex by loadDatasetShape. */
  Eigen::Matrix3f to_library_frame = Eigen::Matrix3f::Identity ();
};

/** \brief One loaded shape of a dataset, in the library's axis convention. rows[i] is the
 * 0-based vertex at ground-truth row i (0..n-1 for same-order data); symmetry_rows[i], when
 * the dataset has symmetry, is the vertex symmetric to rows[i].
 * \ingroup symmatch
 */
struct DatasetShape
{
  std::string name;
  pcl::PointCloud<pcl::PointXYZ> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<int> rows;
  std::vector<int> symmetry_rows;
};

/** \brief Describes the benchmark dataset name ("faust_r", "faust_a" or "scape_a") in
 * root/<name>: its shapes from off/ *.off, the published split (FAUST: 0-79 train, 80-99
 * test; SCAPE: the last 12 of the sorted list test) and the axis convention (identity for
 * FAUST; for SCAPE, whose body axis is x, the rotation (x, y, z) -> (-z, x, -y)). Checks that
 * the expected number of shapes is there (100, or 71 for SCAPE, where mesh052 is absent),
 * that faust_r has a .vts and a .sym.vts file for every shape, and reads the first shape (or
 * its .vts) for row_count. Returns false with error set to a one-line reason (unknown name,
 * missing folder, missing or unreadable file, wrong shape count); out is then unchanged.
 */
bool
describeDataset (const std::string& root, const std::string& name, DatasetDescription& out, std::string& error);

/** \brief Describes a user's own dataset in folder, laid out like the benchmarks: off/ *.off,
 * and optionally corres/. Without corres/ the shapes share one vertex order; with it, every
 * shape needs corres/<name>.vts, and symmetry is used when every shape has
 * corres/<name>.sym.vts (some but not all is an error). The split puts the last
 * shapes.size () / 5 shapes of the sorted list in test, the rest in train; the axis
 * convention is the identity (bring the data to y up, x left/right beforehand, or set
 * to_library_frame afterwards). The name is the folder's last component. Returns false with
 * error set to a one-line reason; out is then unchanged.
 */
bool
describeDatasetFolder (const std::string& folder, DatasetDescription& out, std::string& error);

/** \brief Loads shape index of dataset with loadMesh, rotates it to the library's frame and
 * reads its rows (1-based in the files, 0-based here) and symmetry rows. Refuses a row that
 * names no vertex of the mesh, a row count other than dataset.row_count (for same-order
 * data: a vertex count that differs from the first shape's), and an index beyond the shapes.
 * Returns false with error set to a one-line reason naming the shape; out is then unchanged.
 */
bool
loadDatasetShape (const DatasetDescription& dataset, std::size_t index, DatasetShape& out, std::string& error);

/** \brief The ground truth between two shapes of one dataset: the point of b corresponding
 * to a.vertices[a.rows[i]] is b.vertices[b.rows[i]], so the pairs (a.rows[i], b.rows[i]).
 * Empty if the row counts differ (shapes of different datasets).
 */
std::vector<std::pair<int, int>>
groundTruthPairs (const DatasetShape& a, const DatasetShape& b);

/** \brief The ground-truth symmetry of a shape: the pairs (rows[i], symmetry_rows[i]); empty
 * without symmetry rows.
 */
std::vector<std::pair<int, int>>
symmetryPairs (const DatasetShape& shape);

/** \brief Per vertex of shape, the ground-truth row whose vertex is nearest to it (3D): its
 * own row when it is a row vertex (the lowest of them when several rows name it), ties to
 * the lowest row; so that any vertex, not only a row vertex, has a partner on every other
 * shape of the dataset (rows[row]) and, with symmetry, on the shape itself
 * (symmetry_rows[row]). The identity for same-order data. Empty when the shape has no rows,
 * a row names no vertex or a vertex is not finite.
 */
std::vector<int>
rowOfVertex (const DatasetShape& shape);

/** \brief The evaluation pairs: every ordered pair (i, j), i != j, of test shapes, as
 * positions in dataset.shapes, in ascending order of (i, j).
 */
std::vector<std::pair<std::size_t, std::size_t>>
testPairs (const DatasetDescription& dataset);

/** \brief Adds i.i.d. Gaussian noise of standard deviation sigma to every coordinate, drawn
 * from pcl::symmatch::Random (seed), so that one seed gives the same noisy cloud on every
 * machine.
 */
void
addGaussianNoise (pcl::PointCloud<pcl::PointXYZ>& cloud, double sigma, std::uint64_t seed);

/** \brief The FAUST-N noise level for cloud: sigma = 0.01 for a FAUST body ~1.7 units tall,
 * i.e. 0.59 % (0.01 / 1.7) of the cloud's height, its extent along y (so apply the axis
 * convention first). 0 for an empty cloud.
 */
double
faustNoiseSigma (const pcl::PointCloud<pcl::PointXYZ>& cloud);

/** \brief The seed of the noise for shape shape_index (its position in
 * DatasetDescription::shapes): base_seed + shape_index, so every method evaluated with one
 * base seed sees the same noisy clouds.
 */
inline std::uint64_t
noiseSeed (std::uint64_t base_seed, std::size_t shape_index)
{
  return base_seed + std::uint64_t (shape_index);
}

}  // namespace symmatch
}  // namespace pcl
