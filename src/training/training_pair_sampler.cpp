#include "common/random.h"
#include <pcl/symmatch/data/partial_shape.h>
#include <pcl/symmatch/data/surface_sampling.h>
#include <pcl/symmatch/training/training_pair_sampler.h>

#include <pcl/common/point_tests.h>
#include <pcl/kdtree/kdtree_flann.h>

namespace pcl {
namespace symmatch {

namespace {

/** The reason why shape cannot give a pair (empty when it can). */
std::string
shapeProblem (const TrainingShape& shape, int points, bool with_symmetry, bool mirroring)
{
  const std::string where = "shape '" + shape.name + "': ";
  const int n = int (shape.vertices.size ());
  if (n < points)
    return where + std::to_string (n) + " vertices, fewer than the " + std::to_string (points) + " points asked for";
  if (shape.row_of_vertex.size () != shape.vertices.size ())
    return where + std::to_string (shape.row_of_vertex.size ()) + " rows of vertices for " + std::to_string (n) +
           " vertices";
  const int rows = int (shape.row_vertex.size ());
  for (int v = 0; v < n; ++v) {
    if (!pcl::isFinite (shape.vertices[v]))
      return where + "vertex " + std::to_string (v) + " is not finite";
    if (shape.row_of_vertex[v] < 0 || shape.row_of_vertex[v] >= rows)
      return where + "vertex " + std::to_string (v) + " has row " + std::to_string (shape.row_of_vertex[v]) + " of " +
             std::to_string (rows);
  }
  for (int r = 0; r < rows; ++r)
    if (shape.row_vertex[r] < 0 || shape.row_vertex[r] >= n)
      return where + "row " + std::to_string (r) + " names vertex " + std::to_string (shape.row_vertex[r]) + " of " +
             std::to_string (n);
  if (!with_symmetry && !mirroring)
    return {};
  if (shape.symmetric_vertex.size () != shape.vertices.size ())
    return where + "symmetry (or mirror augmentation) asked for, but the shape has no symmetric vertices";
  // Mirrored clouds alone can do without a vertex's symmetric one (-1: no partner).
  const int lowest = with_symmetry ? 0 : -1;
  for (int v = 0; v < n; ++v)
    if (shape.symmetric_vertex[v] < lowest || shape.symmetric_vertex[v] >= n)
      return where + "vertex " + std::to_string (v) + " has symmetric vertex " +
             std::to_string (shape.symmetric_vertex[v]) + " of " + std::to_string (n);
  return {};
}

/** The sampled points of a shape, clean, and the sampled point nearest to any vertex: the
 * vertex itself when it is sampled (most lookups, as most vertices are), else the first
 * sampled one of its TrainingShape::neighbours, else a kd-tree's answer, the tree built at the
 * first such lookup. Answers are kept since many-to-one rows ask for one vertex several times.
 */
class SampledPoints
{
public:
  /** The points, and per point the vertex whose part it takes (itself, for a vertex). */
  SampledPoints (const TrainingShape& shape, const pcl::PointCloud<pcl::PointXYZ>& points,
                 const std::vector<int>& parts)
  : shape_ (shape), points_ (new pcl::PointCloud<pcl::PointXYZ> (points)), in_sample_ (shape.vertices.size (), -1)
  {
    // A vertex whose part several points take answers with the first of them.
    for (std::size_t k = parts.size (); k-- > 0;)
      in_sample_[parts[k]] = int (k);
    nearest_ = in_sample_;
    if (shape.neighbours.size () == shape.vertices.size () * std::size_t (training_shape_neighbours))
      lists_ = shape.neighbours.data ();
  }

  /** The index in the sample of the sampled point nearest to vertex v of the shape. */
  int
  nearest (int v)
  {
    if (nearest_[v] >= 0)
      return nearest_[v];
    if (lists_) {
      const int* list = lists_ + std::size_t (v) * training_shape_neighbours;
      for (int k = 0; k < training_shape_neighbours && list[k] >= 0; ++k)
        if (in_sample_[list[k]] >= 0)
          return nearest_[v] = in_sample_[list[k]];
    }
    if (!tree_built_) {
      tree_.setInputCloud (points_);
      tree_built_ = true;
    }
    tree_.nearestKSearch (shape_.vertices[v], 1, found_, squared_);
    return nearest_[v] = found_.front ();
  }

  const pcl::PointCloud<pcl::PointXYZ>&
  points () const
  {
    return *points_;
  }

private:
  const TrainingShape& shape_;
  pcl::PointCloud<pcl::PointXYZ>::Ptr points_;
  std::vector<int> in_sample_, nearest_;
  const int* lists_ = nullptr;  // shape_.neighbours, when it holds a list for every vertex
  pcl::KdTreeFLANN<pcl::PointXYZ> tree_;
  bool tree_built_ = false;
  std::vector<int> found_;
  std::vector<float> squared_;
};

/** The points of one training cloud of shape, clean, and per point the vertex whose part it
 * takes: sampled vertices, or (Subsampling::SURFACE) points on the triangles, each taking
 * the part of its triangle's nearest corner, with an uneven density with probability
 * augmentation.uneven (drawn only then, so that other runs keep their random stream). With
 * a region, only the vertices it contains (or the triangles whose centroids it contains).
 */
bool
drawPoints (const TrainingShape& shape, int count, const AugmentationOptions& augmentation, const PartialRegion* region,
            Random& random, pcl::PointCloud<pcl::PointXYZ>& cloud, std::vector<int>& parts, std::string& error)
{
  if (augmentation.subsampling != Subsampling::SURFACE) {
    if (!region)
      parts = subsample (shape.vertices, count, augmentation.subsampling, random);
    else {
      // Drawn among the kept vertices, then named by their places in the shape.
      std::vector<int> kept;
      pcl::PointCloud<pcl::PointXYZ> pool;
      const std::vector<bool> inside = region->containedPoints (shape.vertices);
      for (std::size_t v = 0; v < inside.size (); ++v)
        if (inside[v]) {
          kept.push_back (int (v));
          pool.push_back (shape.vertices[v]);
        }
      parts = subsample (pool, count, augmentation.subsampling, random);
      for (int& v : parts)
        v = kept[std::size_t (v)];
    }
    cloud.clear ();
    for (int v : parts)
      cloud.push_back (shape.vertices[std::size_t (v)]);
    if (cloud.empty ()) {
      error = "shape '" + shape.name + "': the partial region keeps no vertex";
      return false;
    }
    return true;
  }
  SurfaceDensity density;
  density.uneven = augmentation.uneven > 0 && random.uniform () < augmentation.uneven;
  SurfaceSamples samples;
  if (!sampleSurface (shape.vertices,
                      region ? region->containedTriangles (shape.vertices, shape.triangles) : shape.triangles,
                      std::size_t (count), density, random, samples, error)) {
    error = "shape '" + shape.name + "': " + error;
    return false;
  }
  cloud = std::move (samples.points);
  parts = std::move (samples.nearest_vertex);
  return true;
}

/** Augments a copy of the clean sampled points and normalises it as the model's input,
 * mirrored (x -> -x, as the loss makes its flipped clouds) when asked.
 */
bool
networkInput (const pcl::PointCloud<pcl::PointXYZ>& clean, const AugmentationOptions& augmentation,
              const InputNormalization& normalization, const Eigen::Matrix3d& orientation, bool mirrored,
              Random& random, MatrixT<float>& out)
{
  pcl::PointCloud<pcl::PointXYZ> cloud = clean;
  augment (cloud, augmentation, random);
  Eigen::MatrixXf points (Eigen::Index (cloud.size ()), 3);
  for (std::size_t k = 0; k < cloud.size (); ++k)
    points.row (Eigen::Index (k)) = cloud[k].getVector3fMap ().transpose ();
  if (!orientedInput (points, normalization, orientation, out))
    return false;
  if (mirrored)
    out.col (0) = -out.col (0);
  return true;
}

}  // namespace

bool
orientedInput (const Eigen::MatrixXf& points, const InputNormalization& normalization,
               const Eigen::Matrix3d& orientation, Eigen::MatrixXf& out)
{
  std::vector<InputTransform> candidates;
  if (!normalization.candidates (points, candidates))
    return false;
  out = candidates[orientedCandidate (candidates, orientation)].apply (points);
  return true;
}

std::size_t
orientedCandidate (const std::vector<InputTransform>& candidates, const Eigen::Matrix3d& orientation)
{
  std::size_t nearest = 0;
  for (std::size_t c = 1; c < candidates.size (); ++c)
    if ((candidates[c].rotation * orientation.transpose ()).trace () >
        (candidates[nearest].rotation * orientation.transpose ()).trace ())
      nearest = c;
  return nearest;
}

bool
makeTrainingPair (const TrainingShape& x, const TrainingShape& y, int points, const AugmentationOptions& augmentation,
                  const InputNormalization& normalization, bool with_symmetry, Random& random,
                  TrainingPair<float>& pair, std::string& error)
{
  if (points < 1) {
    error = "a training pair needs at least 1 point per cloud, not " + std::to_string (points);
    return false;
  }
  if (!checkAugmentation (augmentation, error) || !normalization.isValid (error))
    return false;
  const bool mirroring = augmentation.mirror > 0;
  for (const TrainingShape* shape : {&x, &y}) {
    // Points on a surface are not its vertices: any number of them may be drawn.
    const bool on_surface = augmentation.subsampling == Subsampling::SURFACE;
    error = shapeProblem (*shape, on_surface ? 0 : points, with_symmetry, mirroring);
    if (!error.empty ())
      return false;
  }
  if (x.row_vertex.size () != y.row_vertex.size ()) {
    error = "shapes '" + x.name + "' and '" + y.name + "' have different row counts (" +
            std::to_string (x.row_vertex.size ()) + ", " + std::to_string (y.row_vertex.size ()) + ")";
    return false;
  }

  // Drawn only when mirroring, so that runs without it keep their random stream.
  const bool mirror_x = mirroring && random.uniform () < augmentation.mirror;
  const bool mirror_y = mirroring && random.uniform () < augmentation.mirror;
  // Likewise drawn only when x may be partial; a partial x is the part of x a region keeps.
  PartialRegion region;
  const bool partial_x = augmentation.partial > 0 && random.uniform () < augmentation.partial;
  if (partial_x) {
    static const PartialKind kinds[] = {PartialKind::CUTS, PartialKind::TWO_CUTS, PartialKind::HOLES};
    if (!drawPartialRegion (x.vertices, x.triangles, kinds[random.uniformIndex (3)], random, region, error)) {
      error = "shape '" + x.name + "', partial: " + error;
      return false;
    }
  }
  pcl::PointCloud<pcl::PointXYZ> cloud_x, cloud_y;
  std::vector<int> sx, sy;  // per point, the vertex whose part it takes
  if (!drawPoints (x, points, augmentation, partial_x ? &region : nullptr, random, cloud_x, sx, error) ||
      !drawPoints (y, points, augmentation, nullptr, random, cloud_y, sy, error))
    return false;
  SampledPoints sampled_x (x, cloud_x, sx), sampled_y (y, cloud_y, sy);
  TrainingPair<float> result;
  result.map_xy.resize (sx.size ());
  for (std::size_t k = 0; k < sx.size (); ++k) {
    // In a mirror image every vertex stands where its symmetric vertex stood, and takes its
    // part; a vertex without one leaves its point without a partner.
    const int part = mirror_x ? x.symmetric_vertex[sx[k]] : sx[k];
    const int image = part < 0 ? -1 : correspondingVertex (x, y, part);
    const int target = mirror_y && image >= 0 ? y.symmetric_vertex[image] : image;
    result.map_xy[k] = target < 0 ? -1 : sampled_y.nearest (target);
  }
  if (with_symmetry) {
    result.sym_x.resize (sx.size ());
    result.sym_y.resize (sy.size ());
    // In a partial x, a point whose symmetric vertex was cut away has no symmetric point.
    for (std::size_t k = 0; k < sx.size (); ++k) {
      const int partner = x.symmetric_vertex[sx[k]];
      result.sym_x[k] =
          partial_x && !region.contains (x.vertices[partner].getVector3fMap ()) ? -1 : sampled_x.nearest (partner);
    }
    for (std::size_t k = 0; k < sy.size (); ++k)
      result.sym_y[k] = sampled_y.nearest (y.symmetric_vertex[sy[k]]);
  }
  if (!networkInput (sampled_x.points (), augmentation, normalization, x.orientation, mirror_x, random, result.x) ||
      !networkInput (sampled_y.points (), augmentation, normalization, y.orientation, mirror_y, random, result.y)) {
    error = "shapes '" + x.name + "', '" + y.name + "': a sampled cloud could not be normalised (all points coincide)";
    return false;
  }
  pair = std::move (result);
  return true;
}

}  // namespace symmatch
}  // namespace pcl
