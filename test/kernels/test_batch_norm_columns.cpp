#include "common/random.h"
#include "kernels/batch_norm_columns.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace pcl::symmatch;

namespace {

// Columns of 45 rows: two full chunks of 16 floats and a tail.
constexpr Eigen::Index kRows = 45, kChannels = 6;
constexpr std::size_t kSize = std::size_t (kRows * kChannels);

std::vector<float>
randomValues (Random& random, std::size_t count, double low, double high)
{
  std::vector<float> v (count);
  for (float& x : v)
    x = float (random.uniform (low, high));
  return v;
}

/** \brief What every pass of the kernels gives. */
struct Passes
{
  std::vector<float> sums, deviations, inference, xhat, activation, sum_dy, sum_dy_xhat, gradient;

  bool
  operator== (const Passes& o) const
  {
    return sums == o.sums && deviations == o.deviations && inference == o.inference && xhat == o.xhat &&
           activation == o.activation && sum_dy == o.sum_dy && sum_dy_xhat == o.sum_dy_xhat && gradient == o.gradient;
  }
};

/** \brief The passes on z and d, with four per-channel vectors p (kChannels each), every
 * matrix in memory that begins shift floats past what the allocator gave.
 */
Passes
runPasses (const std::vector<float>& z, const std::vector<float>& d, const std::vector<float>& p, std::size_t shift,
           int threads)
{
  // z, d, the inference output, the activation: one block of memory, shifted.
  std::vector<float> memory (shift + 4 * kSize);
  float* zs = memory.data () + shift;
  float* ds = zs + kSize;
  float* inference = ds + kSize;
  float* activation = inference + kSize;
  std::copy (z.begin (), z.end (), zs);
  std::copy (d.begin (), d.end (), ds);
  std::copy (z.begin (), z.end (), inference);
  const float *p0 = p.data (), *p1 = p0 + kChannels, *p2 = p1 + kChannels, *p3 = p2 + kChannels;
  Passes out;
  out.sums.resize (kChannels);
  out.deviations.resize (kChannels);
  out.sum_dy.resize (kChannels);
  out.sum_dy_xhat.resize (kChannels);
  columnSums (zs, kRows, kChannels, static_cast<const float*> (nullptr), out.sums.data (), threads);
  columnSums (zs, kRows, kChannels, p0, out.deviations.data (), threads);
  scaleShiftReluColumns (inference, kRows, kChannels, p0, p1, threads);  // gain p0, offset p1
  // mean p0, inv_std p1, scale p2, shift p3
  normalizeColumnsRelu (zs, activation, kRows, kChannels, p0, p1, p2, p3, threads);
  out.inference.assign (inference, inference + kSize);
  out.xhat.assign (zs, zs + kSize);
  out.activation.assign (activation, activation + kSize);
  reluGradientSums (zs, ds, kRows, kChannels, p2, p3, out.sum_dy.data (), out.sum_dy_xhat.data (), threads);
  // factor p0, mean_dy p1, mean_dy_xhat p2, in place of xhat
  batchNormInputGradient (zs, ds, kRows, kChannels, p2, p3, p0, p1, p2, threads);
  out.gradient.assign (zs, zs + kSize);
  return out;
}

}  // namespace

TEST (BatchNormColumns, PassesComputeTheirFormulas)
{
  Random random (6);
  const std::vector<float> z = randomValues (random, kSize, -2, 2), d = randomValues (random, kSize, -1, 1);
  const std::vector<float> p = randomValues (random, 4 * kChannels, -1, 1);
  const Passes out = runPasses (z, d, p, 0, 2);
  for (Eigen::Index c = 0; c < kChannels; ++c) {
    const std::size_t k = std::size_t (c);
    const double p0 = p[k], p1 = p[kChannels + k], p2 = p[2 * kChannels + k], p3 = p[3 * kChannels + k];
    double sum = 0, deviations = 0, sum_dy = 0, sum_dy_xhat = 0;
    for (Eigen::Index r = 0; r < kRows; ++r) {
      const std::size_t i = std::size_t (c * kRows + r);
      const double x = z[i], xhat = (x - p0) * p1;
      sum += x;
      deviations += (x - p0) * (x - p0);
      EXPECT_NEAR (out.inference[i], std::max (0.0, p0 * x + p1), 1e-5);
      EXPECT_NEAR (out.xhat[i], xhat, 1e-5);
      EXPECT_NEAR (out.activation[i], std::max (0.0, p2 * xhat + p3), 1e-5);
      // The mask as the kernels see it: on the float xhat.
      const double dy = p2 * double (out.xhat[i]) + p3 > 0 ? double (d[i]) : 0.0;
      sum_dy += dy;
      sum_dy_xhat += dy * xhat;
      EXPECT_NEAR (out.gradient[i], p0 * (dy - p1 - xhat * p2), 1e-5);
    }
    EXPECT_NEAR (out.sums[k], sum, 1e-4);
    EXPECT_NEAR (out.deviations[k], deviations, 1e-4);
    EXPECT_NEAR (out.sum_dy[k], sum_dy, 1e-4);
    EXPECT_NEAR (out.sum_dy_xhat[k], sum_dy_xhat, 1e-4);
  }
}

TEST (BatchNormColumns, BitsDependNeitherOnTheAddressNorOnTheThreads)
{
  // Memory from the allocator lies at different addresses from run to run: a vectorised pass
  // that began with scalar steps up to an aligned address would round differently each time.
  Random random (7);
  const std::vector<float> z = randomValues (random, kSize, -2, 2), d = randomValues (random, kSize, -1, 1);
  const std::vector<float> p = randomValues (random, 4 * kChannels, -1, 1);
  const Passes reference = runPasses (z, d, p, 0, 1);
  for (std::size_t shift = 1; shift < 16; ++shift)
    for (int threads : {1, 2})
      EXPECT_TRUE (runPasses (z, d, p, shift, threads) == reference)
          << "shifted by " << shift << " floats, " << threads << " threads";
}
