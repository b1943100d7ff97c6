#pragma once

#include <pcl/symmatch/nn/input_normalization.h>
#include <pcl/symmatch/nn/point_net.h>

#include <pcl/memory.h>

#include <memory>

namespace pcl {
namespace symmatch {

/** \brief A trained embedding: the network in single precision and the input normalisation
 * it was trained with. Inference is const and may run from several threads at once.
 * \ingroup symmatch
 */
class EmbeddingModel
{
public:
  using Ptr = shared_ptr<EmbeddingModel>;
  using ConstPtr = shared_ptr<const EmbeddingModel>;

  explicit EmbeddingModel (const PointNetConfig& config = PointNetConfig (),
                           const InputNormalization& normalization = InputNormalization ())
  : network_ (config), normalization_ (normalization)
  {}

  PointNet<float>&
  getNetwork ()
  {
    return network_;
  }
  const PointNet<float>&
  getNetwork () const
  {
    return network_;
  }

  const InputNormalization&
  getNormalization () const
  {
    return normalization_;
  }
  void
  setNormalization (const InputNormalization& normalization)
  {
    normalization_ = normalization;
  }

  /** \brief k, the size of one descriptor. */
  int
  getEmbeddingSize () const
  {
    return network_.getConfig ().embedding_size;
  }

  /** \brief Normalises one cloud (n x 3, any position and scale) and embeds it: n x k rows
   * of unit length. Returns false (PCL_ERROR) on an empty, degenerate or non-finite cloud.
   */
  bool
  embed (const Eigen::MatrixXf& points, Eigen::MatrixXf& embedding, int threads = 1) const
  {
    Eigen::MatrixXf normalized;
    return normalization_.apply (points, normalized) && network_.embed (normalized, embedding, threads);
  }

private:
  PointNet<float> network_;
  InputNormalization normalization_;
};

}  // namespace symmatch
}  // namespace pcl
