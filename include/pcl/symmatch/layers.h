#pragma once

#include <Eigen/Core>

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
  */
template <typename Scalar>
struct LinearView
{
  Eigen::Map<const RowMatrixT<Scalar>> weight;
  Eigen::Map<const VectorT<Scalar>> bias;
};

/** \brief Gradient slots of a linear layer, same layout as LinearView. */
template <typename Scalar>
struct LinearGrad
{
  Eigen::Map<RowMatrixT<Scalar>> weight;
  Eigen::Map<VectorT<Scalar>> bias;
};

/** \brief Batch-norm scale (gamma) and shift (beta). */
template <typename Scalar>
struct BatchNormView
{
  Eigen::Map<const VectorT<Scalar>> scale;
  Eigen::Map<const VectorT<Scalar>> shift;
};

template <typename Scalar>
struct BatchNormGrad
{
  Eigen::Map<VectorT<Scalar>> scale;
  Eigen::Map<VectorT<Scalar>> shift;
};

/** \brief Running mean and (unbiased) variance of a batch-norm layer. */
template <typename Scalar>
struct BatchNormStats
{
  Eigen::Map<VectorT<Scalar>> mean;
  Eigen::Map<VectorT<Scalar>> var;
};

/** \brief What a training batch-norm + ReLU pass keeps for its backward pass. */
template <typename Scalar>
struct BatchNormCache
{
  MatrixT<Scalar> normalized;  // (z - mean) / sqrt(var + eps)
  MatrixT<Scalar> activation;  // relu(scale * normalized + shift)
  VectorT<Scalar> mean, var;   // batch mean and biased batch variance
  VectorT<Scalar> inv_std;
};

/** \brief PyTorch's batch-norm constants. */
constexpr double kBatchNormEps = 1e-5;
constexpr double kBatchNormMomentum = 0.1;

/** \brief z = x W^T + b. */
template <typename Scalar>
void
linearForward (const MatrixT<Scalar>& x, const LinearView<Scalar>& layer, MatrixT<Scalar>& z, int threads = 1);

/** \brief Adds dW += dz^T x and db += column sums of dz; when dx is given, dx = dz W. */
template <typename Scalar>
void
linearBackward (const MatrixT<Scalar>& x, const MatrixT<Scalar>& dz, const LinearView<Scalar>& layer,
                LinearGrad<Scalar>& grad, MatrixT<Scalar>* dx, int threads = 1);

/** \brief Training batch norm over the rows of z, then ReLU; z is consumed (moved into the
  * cache). Batch norm and ReLU are fused so that each channel is read and written once.
  */
template <typename Scalar>
void
batchNormReluForward (MatrixT<Scalar>& z, const BatchNormView<Scalar>& bn, BatchNormCache<Scalar>& cache,
                      int threads);

/** \brief Inference batch norm with running statistics, then ReLU, in place. */
template <typename Scalar>
void
batchNormReluInference (MatrixT<Scalar>& z, const BatchNormView<Scalar>& bn,
                        const Eigen::Map<const VectorT<Scalar>>& running_mean,
                        const Eigen::Map<const VectorT<Scalar>>& running_var, int threads);

/** \brief Backward of batchNormReluForward: d (gradient w.r.t. the activation) becomes the
  * gradient w.r.t. z in place; adds the scale and shift gradients.
  */
template <typename Scalar>
void
batchNormReluBackward (const BatchNormCache<Scalar>& cache, const BatchNormView<Scalar>& bn,
                       BatchNormGrad<Scalar>& grad, MatrixT<Scalar>& d, int threads);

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

#ifdef PCL_NO_PRECOMPILE
#include <pcl/symmatch/impl/layers.hpp>
#endif
