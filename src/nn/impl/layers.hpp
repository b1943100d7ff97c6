#pragma once

#include "kernels/gemm.h"
#include <pcl/symmatch/nn/layers.h>

#include <algorithm>
#include <cmath>

namespace pcl {
namespace symmatch {

template <typename Scalar>
void
linearForward (const MatrixT<Scalar>& x, const LinearView<Scalar>& layer, MatrixT<Scalar>& z, int threads,
               bool add_bias)
{
  z.resize (x.rows (), layer.weight.rows ());
  multiply (x, layer.weight.transpose (), z, Scalar (1), Scalar (0), threads);
  if (add_bias)
    z.rowwise () += layer.bias.transpose ();
}

template <typename Scalar>
void
linearBackward (const MatrixT<Scalar>& x, const MatrixT<Scalar>& dz, const LinearView<Scalar>& layer,
                LinearGrad<Scalar>& grad, MatrixT<Scalar>* dx, int threads, bool bias_gradient)
{
  multiply (dz.transpose (), x, grad.weight, Scalar (1), Scalar (1), threads);
  if (bias_gradient)
    grad.bias += dz.colwise ().sum ().transpose ();
  if (dx) {
    dx->resize (dz.rows (), layer.weight.cols ());
    multiply (dz, layer.weight, *dx, Scalar (1), Scalar (0), threads);
  }
}

template <typename Scalar>
void
batchNormReluForward (const Eigen::Map<const VectorT<Scalar>>& bias, const BatchNormView<Scalar>& bn,
                      BatchNormCache<Scalar>& cache, int threads, const BatchReducer<Scalar>& reduce)
{
  const Eigen::Index rows = cache.normalized.rows (), channels = cache.normalized.cols ();
  cache.activation.resize (rows, channels);
  cache.mean.resize (channels);
  cache.var.resize (channels);
  cache.inv_std.resize (channels);
  // Sums then means, in two passes (mean, then squared deviations) so that the variance has
  // no cancellation; between the passes the sums of all processes are added.
  VectorT<Scalar> sums (channels + 1);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index c = 0; c < channels; ++c)
    sums[c] = cache.normalized.col (c).sum ();
  sums[channels] = Scalar (rows);
  if (reduce)
    reduce (sums.data (), std::size_t (channels + 1));
  cache.rows = sums[channels];
  const VectorT<Scalar> mean = sums.head (channels) / cache.rows;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index c = 0; c < channels; ++c)
    cache.var[c] = (cache.normalized.col (c).array () - mean[c]).square ().sum ();
  if (reduce)
    reduce (cache.var.data (), std::size_t (channels));
  cache.var /= cache.rows;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index c = 0; c < channels; ++c) {
    auto column = cache.normalized.col (c).array ();
    const Scalar inv_std = Scalar (1) / std::sqrt (cache.var[c] + Scalar (kBatchNormEps));
    column = (column - mean[c]) * inv_std;
    cache.activation.col (c).array () = (bn.scale[c] * column + bn.shift[c]).max (Scalar (0));
    cache.mean[c] = mean[c] + bias[c];
    cache.inv_std[c] = inv_std;
  }
}

template <typename Scalar>
void
batchNormReluInference (MatrixT<Scalar>& z, const Eigen::Map<const VectorT<Scalar>>& bias,
                        const BatchNormView<Scalar>& bn, const Eigen::Map<const VectorT<Scalar>>& running_mean,
                        const Eigen::Map<const VectorT<Scalar>>& running_var, int threads)
{
  const Eigen::Index channels = z.cols ();
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index c = 0; c < channels; ++c) {
    const Scalar gain = bn.scale[c] / std::sqrt (running_var[c] + Scalar (kBatchNormEps));
    const Scalar offset = bn.shift[c] + gain * (bias[c] - running_mean[c]);
    z.col (c).array () = (gain * z.col (c).array () + offset).max (Scalar (0));
  }
}

template <typename Scalar>
void
batchNormReluBackward (BatchNormCache<Scalar>& cache, const BatchNormView<Scalar>& bn, BatchNormGrad<Scalar>& grad,
                       int threads, const BatchReducer<Scalar>& reduce)
{
  const Eigen::Index rows = cache.normalized.rows (), channels = cache.normalized.cols ();
  // Through the ReLU: zero where the forward pass clipped (recomputed as it was computed).
  // Plain loops: omp simd lets the compiler vectorise the masked sums.
  VectorT<Scalar> sums (2 * channels);  // sum dy, then sum dy * xhat, per channel
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index c = 0; c < channels; ++c) {
    const Scalar* xhat = cache.normalized.col (c).data ();
    const Scalar* d_act = cache.activation.col (c).data ();
    const Scalar scale = bn.scale[c], shift = bn.shift[c];
    Scalar sum_dy = 0, sum_dy_xhat = 0;
#pragma omp simd reduction(+ : sum_dy, sum_dy_xhat)
    for (Eigen::Index i = 0; i < rows; ++i) {
      const Scalar d = d_act[i];  // loaded unconditionally, so the select needs no branch
      const Scalar dy = scale * xhat[i] + shift > Scalar (0) ? d : Scalar (0);
      sum_dy += dy;
      sum_dy_xhat += dy * xhat[i];
    }
    // This process's share of the parameter gradients; the processes add their gradients later.
    grad.shift[c] += sum_dy;
    grad.scale[c] += sum_dy_xhat;
    sums[c] = sum_dy;
    sums[channels + c] = sum_dy_xhat;
  }
  if (reduce)
    reduce (sums.data (), std::size_t (2 * channels));
  const Scalar inv_rows = Scalar (1) / cache.rows;
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index c = 0; c < channels; ++c) {
    Scalar* xhat = cache.normalized.col (c).data ();
    const Scalar* d_act = cache.activation.col (c).data ();
    const Scalar scale = bn.scale[c], shift = bn.shift[c];
    const Scalar factor = scale * cache.inv_std[c];
    const Scalar mean_dy = inv_rows * sums[c], mean_dy_xhat = inv_rows * sums[channels + c];
#pragma omp simd
    for (Eigen::Index i = 0; i < rows; ++i) {
      const Scalar d = d_act[i];
      const Scalar dy = scale * xhat[i] + shift > Scalar (0) ? d : Scalar (0);
      xhat[i] = factor * (dy - mean_dy - xhat[i] * mean_dy_xhat);
    }
  }
}

template <typename Scalar>
void
updateRunningStats (const BatchNormCache<Scalar>& cache, BatchNormStats<Scalar>& running)
{
  const Scalar rows = cache.rows;
  const Scalar unbiased = rows > Scalar (1) ? rows / (rows - Scalar (1)) : Scalar (1);
  const Scalar m = Scalar (kBatchNormMomentum);
  running.mean = (Scalar (1) - m) * running.mean + m * cache.mean;
  running.var = (Scalar (1) - m) * running.var + (m * unbiased) * cache.var;
}

template <typename Scalar>
void
normalizeRows (const MatrixT<Scalar>& x, MatrixT<Scalar>& y)
{
  const VectorT<Scalar> norms = x.rowwise ().norm ().cwiseMax (Scalar (1e-12));
  y = norms.cwiseInverse ().asDiagonal () * x;
}

template <typename Scalar>
void
normalizeRowsBackward (const MatrixT<Scalar>& x, const MatrixT<Scalar>& y, const MatrixT<Scalar>& dy,
                       MatrixT<Scalar>& dx)
{
  const VectorT<Scalar> norms = x.rowwise ().norm ();
  const VectorT<Scalar> dots = (y.array () * dy.array ()).rowwise ().sum ();
  dx.resize (x.rows (), x.cols ());
  for (Eigen::Index i = 0; i < x.rows (); ++i) {
    // Below the clamp the normalisation is a plain scaling by 1 / 1e-12.
    if (norms[i] > Scalar (1e-12))
      dx.row (i) = (dy.row (i) - dots[i] * y.row (i)) / norms[i];
    else
      dx.row (i) = dy.row (i) / Scalar (1e-12);
  }
}

}  // namespace symmatch
}  // namespace pcl
