#include "common/random.h"
#include "kernels/best_products.h"
#include <pcl/symmatch/embedding_model.h>

#include <pcl/console/print.h>

#include <algorithm>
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
EmbeddingModel::embed (const Eigen::MatrixXf& points, Eigen::MatrixXf& embedding, int threads,
                       InputTransform* transform, FrameChoice choice) const
{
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
  if (!network_.embed (candidates[chosen].apply (points), embedding, threads))
    return false;
  if (transform)
    *transform = candidates[chosen];
  return true;
}

}  // namespace symmatch
}  // namespace pcl
