#pragma once

#include "kernels/kernel_api.h"

#include <Eigen/Core>

namespace pcl {
namespace symmatch {

/** \brief The per-channel passes of batch norm + ReLU (pcl/symmatch/nn/layers.h) over a
 * column-major rows x channels matrix with contiguous columns, one channel per column.
 *
 * They are in the kernels library, built for the build machine's CPU, because each is a
 * streaming pass over every layer's output in which vector width is what pays. Channels are
 * spread over threads; a channel's sums run in the same order whatever the thread count.
 */

/** \brief sums[c] = sum_i z_ic, or sum_i (z_ic - center[c])^2 when center is not null. */
PCL_SYMMATCH_KERNEL_API void
columnSums (const float* z, Eigen::Index rows, Eigen::Index channels, const float* center, float* sums, int threads);
PCL_SYMMATCH_KERNEL_API void
columnSums (const double* z, Eigen::Index rows, Eigen::Index channels, const double* center, double* sums, int threads);

/** \brief Training pass: z_ic becomes (z_ic - mean[c]) inv_std[c], and activation_ic
 * max (0, scale[c] z_ic + shift[c]).
 */
PCL_SYMMATCH_KERNEL_API void
normalizeColumnsRelu (float* z, float* activation, Eigen::Index rows, Eigen::Index channels, const float* mean,
                      const float* inv_std, const float* scale, const float* shift, int threads);
PCL_SYMMATCH_KERNEL_API void
normalizeColumnsRelu (double* z, double* activation, Eigen::Index rows, Eigen::Index channels, const double* mean,
                      const double* inv_std, const double* scale, const double* shift, int threads);

/** \brief Inference pass, in place: z_ic becomes max (0, gain[c] z_ic + offset[c]). */
PCL_SYMMATCH_KERNEL_API void
scaleShiftReluColumns (float* z, Eigen::Index rows, Eigen::Index channels, const float* gain, const float* offset,
                       int threads);
PCL_SYMMATCH_KERNEL_API void
scaleShiftReluColumns (double* z, Eigen::Index rows, Eigen::Index channels, const double* gain, const double* offset,
                       int threads);

/** \brief Backward, first pass: with dy_ic = d_act_ic where scale[c] xhat_ic + shift[c] > 0
 * and 0 elsewhere (the ReLU), sum_dy[c] = sum_i dy_ic and sum_dy_xhat[c] = sum_i dy_ic xhat_ic.
 */
PCL_SYMMATCH_KERNEL_API void
reluGradientSums (const float* xhat, const float* d_act, Eigen::Index rows, Eigen::Index channels, const float* scale,
                  const float* shift, float* sum_dy, float* sum_dy_xhat, int threads);
PCL_SYMMATCH_KERNEL_API void
reluGradientSums (const double* xhat, const double* d_act, Eigen::Index rows, Eigen::Index channels,
                  const double* scale, const double* shift, double* sum_dy, double* sum_dy_xhat, int threads);

/** \brief Backward, second pass, in place: xhat_ic becomes
 * factor[c] (dy_ic - mean_dy[c] - xhat_ic mean_dy_xhat[c]), dy as in reluGradientSums.
 */
PCL_SYMMATCH_KERNEL_API void
batchNormInputGradient (float* xhat, const float* d_act, Eigen::Index rows, Eigen::Index channels, const float* scale,
                        const float* shift, const float* factor, const float* mean_dy, const float* mean_dy_xhat,
                        int threads);
PCL_SYMMATCH_KERNEL_API void
batchNormInputGradient (double* xhat, const double* d_act, Eigen::Index rows, Eigen::Index channels,
                        const double* scale, const double* shift, const double* factor, const double* mean_dy,
                        const double* mean_dy_xhat, int threads);

}  // namespace symmatch
}  // namespace pcl
