#pragma once

#include "kernels/batch_norm_columns.h"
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
  Scalar* z = cache.normalized.data ();
  cache.activation.resize (rows, channels);
  cache.var.resize (channels);
  // Sums then means, in two passes (mean, then squared deviations) so that the variance has
  // no cancellation; between the passes the sums of all processes are added.
  VectorT<Scalar> sums (channels + 1);
  columnSums (z, rows, channels, static_cast<const Scalar*> (nullptr), sums.data (), threads);
  sums[channels] = Scalar (rows);
  if (reduce)
    reduce (sums.data (), std::size_t (channels + 1));
  cache.rows = sums[channels];
  const VectorT<Scalar> mean = sums.head (channels) / cache.rows;
  columnSums (z, rows, channels, mean.data (), cache.var.data (), threads);
  if (reduce)
    reduce (cache.var.data (), std::size_t (channels));
  cache.var /= cache.rows;
  cache.inv_std = (cache.var.array () + Scalar (kBatchNormEps)).sqrt ().inverse ();
  normalizeColumnsRelu (z, cache.activation.data (), rows, channels, mean.data (), cache.inv_std.data (),
                        bn.scale.data (), bn.shift.data (), threads);
  cache.mean = mean + bias;
}

template <typename Scalar>
void
batchNormReluInference (MatrixT<Scalar>& z, const Eigen::Map<const VectorT<Scalar>>& bias,
                        const BatchNormView<Scalar>& bn, const Eigen::Map<const VectorT<Scalar>>& running_mean,
                        const Eigen::Map<const VectorT<Scalar>>& running_var, int threads)
{
  const VectorT<Scalar> gain = bn.scale.array () / (running_var.array () + Scalar (kBatchNormEps)).sqrt ();
  const VectorT<Scalar> offset = bn.shift.array () + gain.array () * (bias - running_mean).array ();
  scaleShiftReluColumns (z.data (), z.rows (), z.cols (), gain.data (), offset.data (), threads);
}

template <typename Scalar>
void
batchNormReluBackward (BatchNormCache<Scalar>& cache, const BatchNormView<Scalar>& bn, BatchNormGrad<Scalar>& grad,
                       int threads, const BatchReducer<Scalar>& reduce)
{
  const Eigen::Index rows = cache.normalized.rows (), channels = cache.normalized.cols ();
  // Through the ReLU: zero where the forward pass clipped (recomputed as it was computed).
  VectorT<Scalar> sums (2 * channels);  // sum dy, then sum dy * xhat, per channel
  reluGradientSums (cache.normalized.data (), cache.activation.data (), rows, channels, bn.scale.data (),
                    bn.shift.data (), sums.data (), sums.data () + channels, threads);
  // This process's share of the parameter gradients; the processes add their gradients later.
  grad.shift += sums.head (channels);
  grad.scale += sums.tail (channels);
  if (reduce)
    reduce (sums.data (), std::size_t (2 * channels));
  const Scalar inv_rows = Scalar (1) / cache.rows;
  const VectorT<Scalar> factor = bn.scale.cwiseProduct (cache.inv_std);
  const VectorT<Scalar> means = inv_rows * sums;
  batchNormInputGradient (cache.normalized.data (), cache.activation.data (), rows, channels, bn.scale.data (),
                          bn.shift.data (), factor.data (), means.data (), means.data () + channels, threads);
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
