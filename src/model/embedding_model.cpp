#include "common/random.h"
#include "kernels/gemm.h"
#include <pcl/symmatch/embedding_model.h>

#include <pcl/console/print.h>

#include <algorithm>
#include <limits>
#include <vector>

namespace pcl {
namespace symmatch {

float
EmbeddingModel::frameScore (const Eigen::Ref<const Eigen::MatrixXf>& embeddings) const
{
  // Rows of unit length: |e - r|^2 = 2 - 2 e.r, least where the product is greatest. Each
  // reference is taken in blocks, so that the products stay in cache.
  const auto nearest = [&] (const Eigen::MatrixXf& reference) {
    constexpr Eigen::Index block = 512;
    Eigen::VectorXf best = Eigen::VectorXf::Constant (embeddings.rows (), -2.0f);
    Eigen::MatrixXf products;
    for (Eigen::Index begin = 0; begin < reference.rows (); begin += block) {
      const Eigen::Index size = std::min (block, reference.rows () - begin);
      products.resize (embeddings.rows (), size);
      multiply (embeddings, reference.middleRows (begin, size).transpose (), products);
      best = best.cwiseMax (products.rowwise ().maxCoeff ());
    }
    return best;
  };
  const Eigen::VectorXf right = nearest (reference_);
  if (turned_reference_.rows () == 0)
    return (2.0f - 2.0f * right.array ()).mean ();
  const Eigen::VectorXf turned = nearest (turned_reference_);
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
    if (reference_.rows () == 0 || reference_.cols () != k ||
        (turned_reference_.rows () > 0 && turned_reference_.cols () != k)) {
      PCL_ERROR ("[pcl::symmatch::EmbeddingModel::embed] the model chooses frames but has no reference embeddings\n");
      return false;
    }
    // All candidates in one batch, on points drawn by a fixed seed; its products are larger
    // than one small cloud's.
    const int n = int (points.rows ());
    Random random (0);
    const std::vector<int> picked = random.sampleWithoutReplacement (n, std::min (n, frame_choice_points));
    const Eigen::Index size = Eigen::Index (picked.size ());
    Eigen::MatrixXf sample (size, 3), batch (size * Eigen::Index (candidates.size ()), 3), batch_embedding;
    for (Eigen::Index i = 0; i < size; ++i)
      sample.row (i) = points.row (picked[std::size_t (i)]);
    std::vector<int> offsets (1, 0);
    for (std::size_t c = 0; c < candidates.size (); ++c) {
      batch.middleRows (Eigen::Index (c) * size, size) = candidates[c].apply (sample);
      offsets.push_back (int (Eigen::Index (c + 1) * size));
    }
    if (!network_.embed (batch, offsets, batch_embedding, threads))
      return false;
    float best = std::numeric_limits<float>::infinity ();
    for (std::size_t c = 0; c < candidates.size (); ++c) {
      const float score = frameScore (batch_embedding.middleRows (Eigen::Index (c) * size, size));
      if (score < best) {
        best = score;
        chosen = c;
      }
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
