#pragma once

#include "kernels/kernel_api.h"

#include <Eigen/Core>

namespace pcl {
namespace symmatch {

/** \brief Each of the rows rows of s (row-major, cols entries each, row i at s + i * ld)
 * replaced by its softmax: exp (s_ij - max_j s_ij), divided by the row's sum.
 *
 * The soft maps' n^2 element-wise passes live here, in the kernels library built for the
 * build machine's CPU, because exp and the row reductions are where vector width pays: with
 * AVX-512 a 3000 x 3000 map's rows take a third of the baseline x86-64 build's time. Rows are
 * spread over threads.
 */
PCL_SYMMATCH_KERNEL_API void
softmaxRows (float* s, Eigen::Index rows, Eigen::Index cols, Eigen::Index ld, int threads);
PCL_SYMMATCH_KERNEL_API void
softmaxRows (double* s, Eigen::Index rows, Eigen::Index cols, Eigen::Index ld, int threads);

/** \brief Backward of softmaxRows, scaled: given the softmax s and dL/ds in ds (same layout),
 * ds becomes scale * dL/dlogits, row by row scale * s * (ds - <ds, s>).
 */
PCL_SYMMATCH_KERNEL_API void
softmaxRowsBackward (const float* s, float* ds, Eigen::Index rows, Eigen::Index cols, Eigen::Index ld, float scale,
                     int threads);
PCL_SYMMATCH_KERNEL_API void
softmaxRowsBackward (const double* s, double* ds, Eigen::Index rows, Eigen::Index cols, Eigen::Index ld, double scale,
                     int threads);

}  // namespace symmatch
}  // namespace pcl
