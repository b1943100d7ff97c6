#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <functional>

namespace pcl {
namespace symmatch {

/** \brief Points x channels activations (column-major: one channel is contiguous). */
template <typename Scalar>
using MatrixT = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <typename Scalar>
using RowMatrixT = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename Scalar>
using VectorT = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

/** \brief A linear layer's weight (out x in, row-major as PyTorch stores it) and bias,
 * viewed inside a flat parameter vector.
 * \ingroup symmatch
 */
template <typename Scalar>
struct LinearView
{
  Eigen::Map<const RowMatrixT<Scalar>> weight;
  Eigen::Map<const VectorT<Scalar>> bias;
};

/** \brief Gradient slots of a linear layer, same layout as LinearView.
 * \ingroup symmatch
 */
template <typename Scalar>
struct LinearGrad
{
  Eigen::Map<RowMatrixT<Scalar>> weight;
  Eigen::Map<VectorT<Scalar>> bias;
};

/** \brief Batch-norm scale (gamma) and shift (beta).
 * \ingroup symmatch
 */
template <typename Scalar>
struct BatchNormView
{
  Eigen::Map<const VectorT<Scalar>> scale;
  Eigen::Map<const VectorT<Scalar>> shift;
};

/** \brief Gradient slots of a batch-norm layer, same layout as BatchNormView.
 * \ingroup symmatch
 */
template <typename Scalar>
struct BatchNormGrad
{
  Eigen::Map<VectorT<Scalar>> scale;
  Eigen::Map<VectorT<Scalar>> shift;
};

/** \brief Running mean and (unbiased) variance of a batch-norm layer.
 * \ingroup symmatch
 */
template <typename Scalar>
struct BatchNormStats
{
  Eigen::Map<VectorT<Scalar>> mean;
  Eigen::Map<VectorT<Scalar>> var;
};

/** \brief What a training batch-norm + ReLU pass keeps for its backward pass.
 * \ingroup symmatch
 */
template <typename Scalar>
struct BatchNormCache
{
  MatrixT<Scalar> normalized;  // (z - mean) / sqrt(var + eps)
  MatrixT<Scalar> activation;  // relu(scale * normalized + shift)
  VectorT<Scalar> mean, var;   // batch mean and biased batch variance
  VectorT<Scalar> inv_std;
  Scalar rows = 0;  // the rows the statistics are over: the whole batch, all processes
};

/** \brief Sums count values over the processes of a data-parallel run, in place, so that
 * each process gets the totals. Batch norm calls it on its per-channel sums, so that every
 * process normalises with the statistics of the whole batch; empty (the default) in a
 * single process.
 */
template <typename Scalar>
using BatchReducer = std::function<void (Scalar* values, std::size_t count)>;

/** \brief PyTorch's batch-norm constants. */
constexpr double kBatchNormEps = 1e-5;
constexpr double kBatchNormMomentum = 0.1;

/** \brief z = x W^T, plus b when add_bias. A layer followed by batch norm leaves the bias to
 * the batch norm functions, which fold it into their per-channel shift (one pass less).
 */
template <typename Scalar>
void
linearForward (const MatrixT<Scalar>& x, const LinearView<Scalar>& layer, MatrixT<Scalar>& z, int threads = 1,
               bool add_bias = true);

/** \brief Adds dW += dz^T x and, when bias_gradient, db += column sums of dz; when dx is
 * given, dx = dz W. Before batch norm the bias gradient is exactly zero (batch norm removes
 * any constant shift), so hidden layers skip it.
 */
template <typename Scalar>
void
linearBackward (const MatrixT<Scalar>& x, const MatrixT<Scalar>& dz, const LinearView<Scalar>& layer,
                LinearGrad<Scalar>& grad, MatrixT<Scalar>* dx, int threads = 1, bool bias_gradient = true);

/** \brief Training batch norm over the rows of cache.normalized (z = x W^T, without the
 * linear bias), then ReLU, in place; cache.mean is the batch mean of z + bias, as PyTorch's
 * running mean expects. Batch norm and ReLU are fused so that each channel is read and
 * written once.
 */
template <typename Scalar>
void
batchNormReluForward (const Eigen::Map<const VectorT<Scalar>>& bias, const BatchNormView<Scalar>& bn,
                      BatchNormCache<Scalar>& cache, int threads, const BatchReducer<Scalar>& reduce = {});

/** \brief Inference batch norm of z + bias with running statistics, then ReLU, in place. */
template <typename Scalar>
void
batchNormReluInference (MatrixT<Scalar>& z, const Eigen::Map<const VectorT<Scalar>>& bias,
                        const BatchNormView<Scalar>& bn, const Eigen::Map<const VectorT<Scalar>>& running_mean,
                        const Eigen::Map<const VectorT<Scalar>>& running_var, int threads);

/** \brief Backward of batchNormReluForward, in the cache's own memory: on entry
 * cache.activation holds the gradient w.r.t. the activation, on return cache.normalized
 * holds the gradient w.r.t. z; adds the scale and shift gradients. The backward pass thus
 * allocates nothing, and the cache is spent.
 */
template <typename Scalar>
void
batchNormReluBackward (BatchNormCache<Scalar>& cache, const BatchNormView<Scalar>& bn, BatchNormGrad<Scalar>& grad,
                       int threads, const BatchReducer<Scalar>& reduce = {});

/** \brief running = (1 - momentum) running + momentum batch, with the unbiased variance. */
template <typename Scalar>
void
updateRunningStats (const BatchNormCache<Scalar>& cache, BatchNormStats<Scalar>& running);

/** \brief Row-wise L2 normalisation y = x / max(|x|, 1e-12) (PyTorch's F.normalize). */
template <typename Scalar>
void
normalizeRows (const MatrixT<Scalar>& x, MatrixT<Scalar>& y);

/** \brief Backward of normalizeRows: dx from dy, given x and y. */
template <typename Scalar>
void
normalizeRowsBackward (const MatrixT<Scalar>& x, const MatrixT<Scalar>& y, const MatrixT<Scalar>& dy,
                       MatrixT<Scalar>& dx);

}  // namespace symmatch
}  // namespace pcl
