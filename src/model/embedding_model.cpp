#include "common/random.h"
#include "kernels/gemm.h"
#include <pcl/symmatch/embedding_model.h>

#include <pcl/console/print.h>

#include <algorithm>
#include <numeric>
#include <vector>

namespace pcl {
namespace symmatch {

float
EmbeddingModel::frameScore (const Eigen::Ref<const Eigen::MatrixXf>& embeddings) const
{
  // Rows of unit length: |e - r|^2 = 2 - 2 e.r, least where the product is greatest. The
  // reference is taken in blocks, so that the products stay in cache.
  constexpr Eigen::Index block = 512;
  Eigen::VectorXf nearest = Eigen::VectorXf::Constant (embeddings.rows (), -1.0f);
  Eigen::MatrixXf products;
  for (Eigen::Index begin = 0; begin < reference_.rows (); begin += block) {
    const Eigen::Index size = std::min (block, reference_.rows () - begin);
    products.resize (embeddings.rows (), size);
    multiply (embeddings, reference_.middleRows (begin, size).transpose (), products);
    nearest = nearest.cwiseMax (products.rowwise ().maxCoeff ());
  }
  return (2.0f - 2.0f * nearest.array ()).mean ();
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
    if (reference_.rows () == 0 || reference_.cols () != getEmbeddingSize ()) {
      PCL_ERROR ("[pcl::symmatch::EmbeddingModel::embed] the model chooses frames but has no reference embeddings\n");
      return false;
    }
    // Scores of the candidates on m points drawn by a fixed seed, all turns in one batch (its
    // products are larger than one small cloud's); false if they cannot be embedded.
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
      for (std::size_t c = 0; c < which.size (); ++c)
        out.push_back (frameScore (batch_embedding.middleRows (Eigen::Index (c) * size, size)));
      return true;
    };
    std::vector<std::size_t> order (candidates.size ());
    std::iota (order.begin (), order.end (), 0);
    std::vector<float> scores;
    if (!score (order, frame_choice_points, 0, scores))
      return false;
    std::sort (order.begin (), order.end (), [&] (std::size_t a, std::size_t b) { return scores[a] < scores[b]; });
    chosen = order[0];
    if (scores[order[1]] < frame_choice_margin * scores[order[0]]) {
      const std::vector<std::size_t> close = {order[0], order[1]};
      if (!score (close, frame_choice_recount, 1, scores))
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
