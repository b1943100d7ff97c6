#include "kernels/support_update.h"

namespace pcl {
namespace symmatch {

namespace {

template <bool kWinners, typename Scalar>
void
update (const Scalar* p, const Scalar* xyz, const int* ids, std::size_t count, Scalar radius_sq, const Scalar* w0,
        const Scalar* w1, const Scalar* w2, std::ptrdiff_t channels, Scalar* best, int* winner)
{
  for (std::size_t m = 0; m < count; ++m) {
    const Scalar* q = xyz + 3 * m;
    const Scalar d0 = q[0] - p[0], d1 = q[1] - p[1], d2 = q[2] - p[2];
    if (d0 * d0 + d1 * d1 + d2 * d2 > radius_sq)
      continue;
    const int j = ids[m];
    // Branch-free, so that the channels vectorise.
    for (std::ptrdiff_t c = 0; c < channels; ++c) {
      const Scalar v = d0 * w0[c] + d1 * w1[c] + d2 * w2[c];
      const bool up = v > best[c];
      best[c] = up ? v : best[c];
      if (kWinners)
        winner[c] = up ? j : winner[c];
    }
  }
}

template <typename Scalar>
void
dispatch (const Scalar* p, const Scalar* xyz, const int* ids, std::size_t count, Scalar radius_sq, const Scalar* w0,
          const Scalar* w1, const Scalar* w2, std::ptrdiff_t channels, Scalar* best, int* winner)
{
  // Inference needs no winners: without them a channel is a compare and a blend fewer.
  if (winner)
    update<true> (p, xyz, ids, count, radius_sq, w0, w1, w2, channels, best, winner);
  else
    update<false> (p, xyz, ids, count, radius_sq, w0, w1, w2, channels, best, winner);
}

}  // namespace

void
supportUpdate (const float* p, const float* xyz, const int* ids, std::size_t count, float radius_sq, const float* w0,
               const float* w1, const float* w2, std::ptrdiff_t channels, float* best, int* winner)
{
  dispatch (p, xyz, ids, count, radius_sq, w0, w1, w2, channels, best, winner);
}

void
supportUpdate (const double* p, const double* xyz, const int* ids, std::size_t count, double radius_sq,
               const double* w0, const double* w1, const double* w2, std::ptrdiff_t channels, double* best, int* winner)
{
  dispatch (p, xyz, ids, count, radius_sq, w0, w1, w2, channels, best, winner);
}

}  // namespace symmatch
}  // namespace pcl
