#pragma once

#include <pcl/symmatch/data/dataset.h>
#include <pcl/symmatch/embedding_model.h>
#include <pcl/symmatch/evaluation/geodesic_error.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief The mean geodesic error of a model's maps between held-out shapes, measured as
 * pcl_symmatch_eval measures it, for choosing the best model while training.
 *
 * To stay cheap enough to run every few hundred iterations it measures a fixed random
 * subset of the ground-truth rows on a fixed set of pairs; the geodesic distances from those
 * rows are computed once, by setShapes.
 * \ingroup symmatch
 */
class Validation
{
public:
  /** \brief The shapes (meshes with their rows, as loadDatasetShape gives them), at most
   * pair_count of their ordered pairs (evenly spread) and at most row_count rows drawn with
   * seed. At least two shapes.
   */
  bool
  setShapes (std::vector<DatasetShape> shapes, std::size_t pair_count, std::size_t row_count, std::uint64_t seed,
             std::string& error);

  /** \brief The mean over the pairs of the mean area-normalised geodesic error of the map
   * that takes each point to its nearest neighbour in embedding space.
   */
  bool
  evaluate (const EmbeddingModel& model, int threads, double& mean_error, std::string& error) const;

  std::size_t
  getPairCount () const
  {
    return pairs_.size ();
  }

  std::size_t
  getRowCount () const
  {
    return rows_.size ();
  }

private:
  std::vector<DatasetShape> shapes_;
  std::vector<std::pair<std::size_t, std::size_t>> pairs_;
  std::vector<int> rows_;  // row positions evaluated
  std::vector<GeodesicError> measures_;
};

}  // namespace symmatch
}  // namespace pcl
