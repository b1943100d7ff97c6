#pragma once

#include "kernels/kernel_api.h"

#include <cstddef>

namespace pcl {
namespace symmatch {

/** \brief The inner loop of localSupport (pcl/symmatch/nn/local_support.h), in the kernels
 * library so that it is built for the build machine's CPU: its channels are wide vectors there
 * (three to four times faster with AVX-512 than the baseline x86-64 build).
 *
 * For each of the count candidate points q (xyz, three values each, ids their rows) within
 * sqrt(radius_sq) of p, and each channel c: if <(w0[c], w1[c], w2[c]), q - p> exceeds best[c],
 * it becomes best[c] and winner[c] the id of q (winner may be null: then only best is kept);
 * ties keep the earlier candidate.
 */
PCL_SYMMATCH_KERNEL_API void
supportUpdate (const float* p, const float* xyz, const int* ids, std::size_t count, float radius_sq, const float* w0,
               const float* w1, const float* w2, std::ptrdiff_t channels, float* best, int* winner);
PCL_SYMMATCH_KERNEL_API void
supportUpdate (const double* p, const double* xyz, const int* ids, std::size_t count, double radius_sq,
               const double* w0, const double* w1, const double* w2, std::ptrdiff_t channels, double* best,
               int* winner);

}  // namespace symmatch
}  // namespace pcl
