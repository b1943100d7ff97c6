#include "common/random.h"
#include "kernels/best_products.h"
#include <pcl/symmatch/embedding_model.h>

#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <vector>

namespace pcl {
namespace symmatch {

float
EmbeddingModel::frameScore (const Eigen::Ref<const Eigen::MatrixXf>& embeddings, int threads) const
{
  Eigen::VectorXf nearest;
  bestProducts (embeddings, reference_, nullptr, nearest, nullptr, threads);
  return (2.0f - 2.0f * nearest.array ()).mean ();
}

float
EmbeddingModel::frameVote (const Eigen::Ref<const Eigen::MatrixXf>& embeddings, int threads) const
{
  Eigen::VectorXf right, turned;
  bestProducts (embeddings, reference_, nullptr, right, nullptr, threads);
  bestProducts (embeddings, turned_reference_, nullptr, turned, nullptr, threads);
  return float ((turned.array () > right.array ()).count ()) / float (std::max<Eigen::Index> (1, embeddings.rows ()));
}

bool
EmbeddingModel::embedInParts (const Eigen::MatrixXf& cloud, const SubsetAveraging& averaging,
                              Eigen::MatrixXf& embedding, int threads) const
{
  const Eigen::Index n = cloud.rows ();
  const Eigen::Index parts =
      averaging.rounds > 0 ? std::max<Eigen::Index> (1, std::lround (double (n) / double (averaging.points))) : 1;
  if (parts == 1)
    return network_.embed (cloud, embedding, threads);
  // Each round is one batch of its parts, each part a cloud of its own (its own max-pool).
  std::vector<int> offsets (1, 0);
  for (Eigen::Index p = 1; p <= parts; ++p)
    offsets.push_back (int (p * n / parts));
  Random random (subset_averaging_seed);
  Eigen::MatrixXf sum = Eigen::MatrixXf::Zero (n, getEmbeddingSize ()), batch (n, 3), part_embedding;
  for (int r = 0; r < averaging.rounds; ++r) {
    const std::vector<int> order = random.sampleWithoutReplacement (int (n), int (n));
    for (Eigen::Index i = 0; i < n; ++i)
      batch.row (i) = cloud.row (order[std::size_t (i)]);
    if (!network_.embed (batch, offsets, part_embedding, threads))
      return false;
    for (Eigen::Index i = 0; i < n; ++i)
      sum.row (order[std::size_t (i)]) += part_embedding.row (i);
  }
  embedding = sum.rowwise ().normalized ();
  return true;
}

bool
EmbeddingModel::embed (const Eigen::MatrixXf& points, Eigen::MatrixXf& embedding, int threads,
                       InputTransform* transform, FrameChoice choice, const SubsetAveraging& averaging) const
{
  if (averaging.rounds < 0 || averaging.points < 1) {
    PCL_ERROR ("[pcl::symmatch::EmbeddingModel::embed] averaging needs rounds >= 0 and points >= 1 (got %d and %d)\n",
               averaging.rounds, averaging.points);
    return false;
  }
  std::vector<InputTransform> candidates;
  if (!normalization_.candidates (points, candidates, threads))
    return false;
  std::size_t chosen = 0;
  if (choice == FrameChoice::INPUT_AXES)
    candidates.front ().rotation.setIdentity ();
  else if (candidates.size () > 1) {
    const int k = getEmbeddingSize ();
    if (reference_.rows () == 0 || reference_.cols () != k) {
      PCL_ERROR ("[pcl::symmatch::EmbeddingModel::embed] the model chooses frames but has no reference embeddings\n");
      return false;
    }
    const bool can_vote = turned_reference_.rows () > 0 && turned_reference_.cols () == k;
    if (choice == FrameChoice::VOTE && !can_vote) {
      PCL_ERROR ("[pcl::symmatch::EmbeddingModel::embed] the model has no turned reference to vote with (a model file "
                 "of version 2: pcl_symmatch_train -reference_only remakes it)\n");
      return false;
    }
    // Scores (the vote, or for a model that cannot vote the distance) of the candidates on m
    // points drawn by a fixed seed, all turns in one batch (its products are larger than one
    // small cloud's); false if they cannot be embedded.
    const auto score = [&] (const std::vector<std::size_t>& which, int m, std::uint64_t seed, std::vector<float>& out) {
      const int n = int (points.rows ());
      Random random (seed);
      const std::vector<int> picked = random.sampleWithoutReplacement (n, std::min (n, m));
      const Eigen::Index size = Eigen::Index (picked.size ());
      Eigen::MatrixXf sample (size, 3), batch (size * Eigen::Index (which.size ()), 3), batch_embedding;
      for (Eigen::Index i = 0; i < size; ++i)
        sample.row (i) = points.row (picked[std::size_t (i)]);
      std::vector<int> offsets (1, 0);
      for (std::size_t c = 0; c < which.size (); ++c) {
        batch.middleRows (Eigen::Index (c) * size, size) = candidates[which[c]].apply (sample);
        offsets.push_back (int (Eigen::Index (c + 1) * size));
      }
      if (!network_.embed (batch, offsets, batch_embedding, threads))
        return false;
      out.clear ();
      for (std::size_t c = 0; c < which.size (); ++c) {
        const auto rows = batch_embedding.middleRows (Eigen::Index (c) * size, size);
        out.push_back (can_vote ? frameVote (rows, threads) : frameScore (rows, threads));
      }
      return true;
    };
    std::vector<std::size_t> order (candidates.size ());
    std::iota (order.begin (), order.end (), 0);
    std::vector<float> scores;
    const int m = !can_vote                     ? frame_distance_points
                  : choice == FrameChoice::VOTE ? frame_vote_points
                                                : frame_choice_points;
    if (!score (order, m, 0, scores))
      return false;
    // Stable: of equal scores, the first turn.
    std::stable_sort (order.begin (), order.end (),
                      [&] (std::size_t a, std::size_t b) { return scores[a] < scores[b]; });
    chosen = order[0];
    if (!can_vote && scores[order[1]] < frame_distance_margin * scores[order[0]]) {
      const std::vector<std::size_t> close = {order[0], order[1]};
      if (!score (close, frame_distance_recount, 1, scores))
        return false;
      chosen = scores[1] < scores[0] ? order[1] : order[0];
    }
  }
  if (!embedInParts (candidates[chosen].apply (points), averaging, embedding, threads))
    return false;
  if (transform)
    *transform = candidates[chosen];
  return true;
}

}  // namespace symmatch
}  // namespace pcl
