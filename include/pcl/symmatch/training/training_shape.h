#pragma once

#include <pcl/symmatch/data/dataset.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief Length of each vertex's list in TrainingShape::neighbours. */
constexpr int training_shape_neighbours = 16;

/** \brief A dataset shape prepared for training: its vertices and, for every vertex, its place
 * in the dataset's shared rows, so that any vertex (not only a row vertex) has a ground-truth
 * partner on every other shape of the dataset and, with symmetry, on the shape itself.
 * \ingroup symmatch
 */
struct TrainingShape
{
  std::string name;
  /** \brief The vertices in the library frame, as loadDatasetShape gives them. */
  pcl::PointCloud<pcl::PointXYZ> vertices;
  /** \brief The mesh's triangles (DatasetShape::triangles), for surface sampling. */
  std::vector<Eigen::Vector3i> triangles;
  /** \brief Per vertex: the ground-truth row whose vertex is nearest to it (3D); its own row
   * when the vertex is a row vertex; ties go to the lowest row.
   */
  std::vector<int> row_of_vertex;
  /** \brief Per row: its vertex (DatasetShape::rows). */
  std::vector<int> row_vertex;
  /** \brief Per vertex: the vertex symmetric to it, symmetry_rows[row_of_vertex[v]]; empty
   * when the shape has no symmetry rows. voteMirrorSymmetry gives one from the geometry
   * instead, with -1 for a vertex it finds none for.
   */
  std::vector<int> symmetric_vertex;
  /** \brief Per vertex, the training_shape_neighbours other vertices nearest to it (3D),
   * nearest first, ties to the lower index, -1 past the last when the shape has fewer;
   * vertex v's start at entry v * training_shape_neighbours. makeTrainingPair looks for the
   * sampled point nearest to a vertex among them first, and builds a kd-tree over the sample
   * only when none of them is sampled or this is empty: a tree per cloud and step made the
   * batch's preparation a few percent of a training step.
   */
  std::vector<int> neighbours;
  /** \brief The rotation that turns the shape to the way the dataset's first training shape
   * stands (orientTrainingShapes; the identity until then). A model that normalises into the
   * principal frame trains on the frame of this orientation (orientedInput).
   */
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity ();
  /** \brief Which of a run's datasets the shape is of (0 for a run on one). Rows are shared
   * within a dataset only: pairs, orientations and the mirror vote stay inside one.
   */
  int dataset = 0;
};

/** \brief Fills out from shape: row_of_vertex by a kd-tree over the row vertices (the identity
 * for same-order data), row_vertex = shape.rows, symmetric_vertex from shape.symmetry_rows,
 * neighbours by a kd-tree over the vertices.
 * Returns false with error set to a one-line reason (no vertices, a non-finite vertex, no rows,
 * a row or symmetry row naming no vertex, symmetry rows of another length than the rows); out
 * is then unchanged.
 */
bool
makeTrainingShape (const DatasetShape& shape, TrainingShape& out, std::string& error);

/** \brief Sets every shape's orientation to the proper rotation that best turns its row
 * vertices, centred, onto those of its dataset's first shape (least squares, Kabsch), the
 * first shape's being the identity: the shapes of a dataset then stand alike whatever frames
 * their files are in, and each dataset's first shape is taken to stand in the library's
 * convention (y up, x left/right), as describeDataset brings the benchmarks. Shapes with
 * another row count than their dataset's first keep theirs.
 */
void
orientTrainingShapes (std::vector<TrainingShape>& shapes);

/** \brief A symmetry of shape from its geometry alone, no ground truth: per vertex, the vertex
 * nearest to its mirror image (x -> -x through the centroid, the vertices first turned by
 * rotation into the frame whose x the mirror reflects), where each of the two is the other's
 * and the image lies within twice the mean distance from a vertex to its nearest other one;
 * -1 elsewhere. A vertex on the mirror plane is its own. On an
 * asymmetric pose a limb whose image falls where the body is not gets -1 rather than a wrong
 * partner, so the mirror augmentation can be trained on data without symmetry ground truth.
 */
std::vector<int>
mirrorNearestSymmetry (const TrainingShape& shape, const Eigen::Matrix3d& rotation);

/** \brief Sets every shape's symmetric_vertex from the shapes' geometry and shared rows alone,
 * no symmetry ground truth, each dataset (TrainingShape::dataset) on its own: each shape's
 * mirrorNearestSymmetry (its vertices turned by its orientation when oriented, else as they
 * are) votes, row by row, for the row symmetric to each row; a row takes the medoid of its
 * votes (by their distance on the dataset's first shape) where more than half of its votes,
 * and at least a tenth as many as the dataset has shapes, lie within twice the first shape's
 * mean nearest-vertex distance of it; a row without one takes the row that chose it, if
 * any, else none (-1). Every vertex then takes the vertex of its row's symmetric row. A pose
 * whose own mirror-nearest vertices are wrong (a body turned or leaning to one side) thereby
 * gets the symmetry the other poses agree on. Shapes with another row count than their
 * dataset's first keep their own mirrorNearestSymmetry.
 */
void
voteMirrorSymmetry (std::vector<TrainingShape>& shapes, bool oriented);

/** \brief The positions in shapes of each dataset's shapes, in order, the datasets in the order
 * their first shapes come.
 */
std::vector<std::vector<std::size_t>>
datasetMembers (const std::vector<TrainingShape>& shapes);

/** \brief The vertex of b corresponding to vertex v of a (two training shapes of one dataset;
 * v must be a vertex of a).
 */
inline int
correspondingVertex (const TrainingShape& a, const TrainingShape& b, int v)
{
  return b.row_vertex[a.row_of_vertex[v]];
}

}  // namespace symmatch
}  // namespace pcl
