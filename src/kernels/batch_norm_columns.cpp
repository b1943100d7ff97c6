#include "kernels/batch_norm_columns.h"

#include "kernels/chunks.h"

namespace pcl {
namespace symmatch {

namespace {

using chunks::Chunk;
using chunks::forChunks;

template <typename Scalar>
void
sums (const Scalar* z, Eigen::Index rows, Eigen::Index channels, const Scalar* center, Scalar* out, int threads)
{
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index c = 0; c < channels; ++c) {
    Chunk<Scalar> sum = Chunk<Scalar>::Zero ();
    if (center)  // the padding is the center: it adds nothing
      forChunks (z + c * rows, rows, center[c], [&] (auto& x) { sum += (x - center[c]).square (); });
    else
      forChunks (z + c * rows, rows, Scalar (0), [&] (auto& x) { sum += x; });
    out[c] = sum.sum ();
  }
}

template <typename Scalar>
void
normalize (Scalar* z, Scalar* activation, Eigen::Index rows, Eigen::Index channels, const Scalar* mean,
           const Scalar* inv_std, const Scalar* scale, const Scalar* shift, int threads)
{
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index c = 0; c < channels; ++c)
    forChunks (z + c * rows, activation + c * rows, rows, Scalar (0), Scalar (0), [&] (auto& x, auto& a) {
      x = (x - mean[c]) * inv_std[c];
      a = (scale[c] * x + shift[c]).max (Scalar (0));
    });
}

template <typename Scalar>
void
scaleShiftRelu (Scalar* z, Eigen::Index rows, Eigen::Index channels, const Scalar* gain, const Scalar* offset,
                int threads)
{
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index c = 0; c < channels; ++c)
    forChunks (z + c * rows, rows, Scalar (0), [&] (auto& x) { x = (gain[c] * x + offset[c]).max (Scalar (0)); });
}

/** \brief d where the ReLU let scale xhat + shift through, 0 where it clipped. Called lane by
 * lane in loops the compiler turns into a vector compare and blend (Eigen 3.4 does not
 * vectorise select).
 */
template <typename Scalar>
inline Scalar
throughRelu (Scalar scale, Scalar shift, Scalar xhat, Scalar d)
{
  return scale * xhat + shift > Scalar (0) ? d : Scalar (0);  // d loaded anyway: no branch
}

template <typename Scalar>
void
gradientSums (const Scalar* xhat, const Scalar* d_act, Eigen::Index rows, Eigen::Index channels, const Scalar* scale,
              const Scalar* shift, Scalar* sum_dy, Scalar* sum_dy_xhat, int threads)
{
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index c = 0; c < channels; ++c) {
    const Scalar a = scale[c], b = shift[c];
    Chunk<Scalar> s_dy = Chunk<Scalar>::Zero (), s_dy_x = Chunk<Scalar>::Zero ();
    // Padded with d = 0, the tail adds nothing.
    forChunks (xhat + c * rows, d_act + c * rows, rows, Scalar (0), Scalar (0), [&] (auto& x, auto& d) {
      for (int j = 0; j < chunks::kLanes<Scalar>; ++j) {
        const Scalar dy = throughRelu (a, b, x[j], d[j]);
        s_dy[j] += dy;
        s_dy_x[j] += dy * x[j];
      }
    });
    sum_dy[c] = s_dy.sum ();
    sum_dy_xhat[c] = s_dy_x.sum ();
  }
}

template <typename Scalar>
void
inputGradient (Scalar* xhat, const Scalar* d_act, Eigen::Index rows, Eigen::Index channels, const Scalar* scale,
               const Scalar* shift, const Scalar* factor, const Scalar* mean_dy, const Scalar* mean_dy_xhat,
               int threads)
{
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index c = 0; c < channels; ++c) {
    const Scalar a = scale[c], b = shift[c], f = factor[c], m = mean_dy[c], mx = mean_dy_xhat[c];
    forChunks (xhat + c * rows, d_act + c * rows, rows, Scalar (0), Scalar (0), [&] (auto& x, auto& d) {
      for (int j = 0; j < chunks::kLanes<Scalar>; ++j) {
        x[j] = f * (throughRelu (a, b, x[j], d[j]) - m - x[j] * mx);
      }
    });
  }
}

}  // namespace

void
columnSums (const float* z, Eigen::Index rows, Eigen::Index channels, const float* center, float* out, int threads)
{
  sums (z, rows, channels, center, out, threads);
}

void
columnSums (const double* z, Eigen::Index rows, Eigen::Index channels, const double* center, double* out, int threads)
{
  sums (z, rows, channels, center, out, threads);
}

void
normalizeColumnsRelu (float* z, float* activation, Eigen::Index rows, Eigen::Index channels, const float* mean,
                      const float* inv_std, const float* scale, const float* shift, int threads)
{
  normalize (z, activation, rows, channels, mean, inv_std, scale, shift, threads);
}

void
normalizeColumnsRelu (double* z, double* activation, Eigen::Index rows, Eigen::Index channels, const double* mean,
                      const double* inv_std, const double* scale, const double* shift, int threads)
{
  normalize (z, activation, rows, channels, mean, inv_std, scale, shift, threads);
}

void
scaleShiftReluColumns (float* z, Eigen::Index rows, Eigen::Index channels, const float* gain, const float* offset,
                       int threads)
{
  scaleShiftRelu (z, rows, channels, gain, offset, threads);
}

void
scaleShiftReluColumns (double* z, Eigen::Index rows, Eigen::Index channels, const double* gain, const double* offset,
                       int threads)
{
  scaleShiftRelu (z, rows, channels, gain, offset, threads);
}

void
reluGradientSums (const float* xhat, const float* d_act, Eigen::Index rows, Eigen::Index channels, const float* scale,
                  const float* shift, float* sum_dy, float* sum_dy_xhat, int threads)
{
  gradientSums (xhat, d_act, rows, channels, scale, shift, sum_dy, sum_dy_xhat, threads);
}

void
reluGradientSums (const double* xhat, const double* d_act, Eigen::Index rows, Eigen::Index channels,
                  const double* scale, const double* shift, double* sum_dy, double* sum_dy_xhat, int threads)
{
  gradientSums (xhat, d_act, rows, channels, scale, shift, sum_dy, sum_dy_xhat, threads);
}

void
batchNormInputGradient (float* xhat, const float* d_act, Eigen::Index rows, Eigen::Index channels, const float* scale,
                        const float* shift, const float* factor, const float* mean_dy, const float* mean_dy_xhat,
                        int threads)
{
  inputGradient (xhat, d_act, rows, channels, scale, shift, factor, mean_dy, mean_dy_xhat, threads);
}

void
batchNormInputGradient (double* xhat, const double* d_act, Eigen::Index rows, Eigen::Index channels,
                        const double* scale, const double* shift, const double* factor, const double* mean_dy,
                        const double* mean_dy_xhat, int threads)
{
  inputGradient (xhat, d_act, rows, channels, scale, shift, factor, mean_dy, mean_dy_xhat, threads);
}

}  // namespace symmatch
}  // namespace pcl
