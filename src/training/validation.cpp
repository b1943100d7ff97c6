#include "common/random.h"
#include <pcl/symmatch/matching/nearest_rows.h>
#include <pcl/symmatch/training/validation.h>

#include <algorithm>
#include <numeric>

namespace pcl {
namespace symmatch {

bool
Validation::setShapes (std::vector<DatasetShape> shapes, std::size_t pair_count, std::size_t row_count,
                       std::uint64_t seed, std::string& error)
{
  if (shapes.size () < 2 || pair_count < 1 || row_count < 1) {
    error = "validation needs at least 2 shapes, 1 pair and 1 row";
    return false;
  }
  const std::size_t rows = shapes.front ().rows.size ();
  for (const DatasetShape& shape : shapes)
    if (shape.rows.size () != rows || rows == 0) {
      error = "validation shape " + shape.name + " has " + std::to_string (shape.rows.size ()) + " rows, expected " +
              std::to_string (rows);
      return false;
    }
  std::vector<std::pair<std::size_t, std::size_t>> all;
  for (std::size_t a = 0; a < shapes.size (); ++a)
    for (std::size_t b = 0; b < shapes.size (); ++b)
      if (a != b)
        all.emplace_back (a, b);
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t k = 0; k < std::min (pair_count, all.size ()); ++k)
    pairs.push_back (all[k * all.size () / std::min (pair_count, all.size ())]);
  Random random (seed);
  std::vector<int> chosen = random.sampleWithoutReplacement (int (rows), int (std::min (row_count, rows)));
  std::sort (chosen.begin (), chosen.end ());

  // Distances only on the shapes that are targets, only from the chosen rows.
  std::vector<GeodesicError> measures (shapes.size ());
  for (std::size_t s = 0; s < shapes.size (); ++s) {
    if (std::none_of (pairs.begin (), pairs.end (), [&] (const auto& pair) { return pair.second == s; }))
      continue;
    std::vector<int> truth;
    for (int r : chosen)
      truth.push_back (shapes[s].rows[r]);
    if (!measures[s].compute (shapes[s].vertices, shapes[s].triangles, truth, error)) {
      error = "validation shape " + shapes[s].name + ": " + error;
      return false;
    }
  }
  shapes_ = std::move (shapes);
  pairs_ = std::move (pairs);
  rows_ = std::move (chosen);
  measures_ = std::move (measures);
  return true;
}

bool
Validation::evaluate (const EmbeddingModel& model, int threads, double& mean_error, std::string& error) const
{
  if (pairs_.empty ()) {
    error = "no validation shapes";
    return false;
  }
  std::vector<Eigen::MatrixXf> embeddings (shapes_.size ());
  for (std::size_t s = 0; s < shapes_.size (); ++s)
    if (!model.embed (shapes_[s].vertices.getMatrixXfMap (3, 4, 0).transpose (), embeddings[s], threads)) {
      error = "cannot embed validation shape " + shapes_[s].name;
      return false;
    }
  double sum = 0.0;
  for (const auto& [a, b] : pairs_) {
    Eigen::MatrixXf queries (Eigen::Index (rows_.size ()), embeddings[a].cols ());
    std::vector<int> truth (rows_.size ());
    for (std::size_t i = 0; i < rows_.size (); ++i) {
      queries.row (Eigen::Index (i)) = embeddings[a].row (shapes_[a].rows[rows_[i]]);
      truth[i] = shapes_[b].rows[rows_[i]];
    }
    std::vector<int> predicted;
    nearestRows (queries, embeddings[b], predicted, threads);
    std::vector<float> errors;
    if (!measures_[b].evaluate (predicted, truth, errors, error))
      return false;
    sum += std::accumulate (errors.begin (), errors.end (), 0.0) / double (errors.size ());
  }
  mean_error = sum / double (pairs_.size ());
  return true;
}

}  // namespace symmatch
}  // namespace pcl
