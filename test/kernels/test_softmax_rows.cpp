#include "common/random.h"
#include "kernels/softmax_rows.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

using namespace pcl::symmatch;

namespace {

// Rows of 37 entries, two full chunks of 16 floats and a tail, stored with a leading
// dimension of 40.
constexpr Eigen::Index kRows = 9, kCols = 37, kLd = 40;

std::vector<float>
randomRows (Random& random, float spread)
{
  std::vector<float> s (kRows * kLd, std::nanf (""));  // the gaps between rows stay NaN
  for (Eigen::Index i = 0; i < kRows; ++i)
    for (Eigen::Index j = 0; j < kCols; ++j)
      s[std::size_t (i * kLd + j)] = float (random.uniform (-spread, spread));
  return s;
}

}  // namespace

TEST (SoftmaxRows, AreTheSoftmaxOfEachRowAndLeaveTheGapsAlone)
{
  Random random (3);
  const std::vector<float> logits = randomRows (random, 30.0f);
  std::vector<float> s = logits;
  softmaxRows (s.data (), kRows, kCols, kLd, 2);
  for (Eigen::Index i = 0; i < kRows; ++i) {
    double max = -INFINITY, total = 0;
    for (Eigen::Index j = 0; j < kCols; ++j)
      max = std::max (max, double (logits[std::size_t (i * kLd + j)]));
    for (Eigen::Index j = 0; j < kCols; ++j)
      total += std::exp (double (logits[std::size_t (i * kLd + j)]) - max);
    for (Eigen::Index j = 0; j < kCols; ++j)
      EXPECT_NEAR (s[std::size_t (i * kLd + j)], std::exp (double (logits[std::size_t (i * kLd + j)]) - max) / total,
                   1e-6);
    for (Eigen::Index j = kCols; j < kLd; ++j)
      EXPECT_TRUE (std::isnan (s[std::size_t (i * kLd + j)]));
  }
}

TEST (SoftmaxRows, BackwardIsTheScaledSoftmaxJacobian)
{
  Random random (4);
  std::vector<float> s = randomRows (random, 3.0f);
  softmaxRows (s.data (), kRows, kCols, kLd, 1);
  const std::vector<float> upstream = randomRows (random, 1.0f);
  std::vector<float> ds = upstream;
  softmaxRowsBackward (s.data (), ds.data (), kRows, kCols, kLd, 2.5f, 2);
  for (Eigen::Index i = 0; i < kRows; ++i) {
    double dot = 0;
    for (Eigen::Index j = 0; j < kCols; ++j)
      dot += double (upstream[std::size_t (i * kLd + j)]) * double (s[std::size_t (i * kLd + j)]);
    for (Eigen::Index j = 0; j < kCols; ++j) {
      const std::size_t k = std::size_t (i * kLd + j);
      EXPECT_NEAR (ds[k], 2.5 * double (s[k]) * (double (upstream[k]) - dot), 1e-6);
    }
  }
}

TEST (SoftmaxRows, BitsDependNeitherOnTheAddressNorOnTheThreads)
{
  // Memory from the allocator lies at different addresses from run to run: a vectorised pass
  // that began with scalar steps up to an aligned address would round differently each time.
  Random random (5);
  const std::vector<float> logits = randomRows (random, 10.0f), upstream = randomRows (random, 1.0f);
  std::vector<float> reference = logits, d_reference = upstream;
  softmaxRows (reference.data (), kRows, kCols, kLd, 1);
  softmaxRowsBackward (reference.data (), d_reference.data (), kRows, kCols, kLd, 0.7f, 1);
  for (std::size_t shift = 1; shift < 16; ++shift)
    for (int threads : {1, 2}) {
      std::vector<float> s (shift + logits.size ()), ds (shift + upstream.size ());
      std::copy (logits.begin (), logits.end (), s.begin () + std::ptrdiff_t (shift));
      std::copy (upstream.begin (), upstream.end (), ds.begin () + std::ptrdiff_t (shift));
      softmaxRows (s.data () + shift, kRows, kCols, kLd, threads);
      softmaxRowsBackward (s.data () + shift, ds.data () + shift, kRows, kCols, kLd, 0.7f, threads);
      EXPECT_EQ (std::memcmp (s.data () + shift, reference.data (), reference.size () * sizeof (float)), 0)
          << "shifted by " << shift << " floats, " << threads << " threads";
      EXPECT_EQ (std::memcmp (ds.data () + shift, d_reference.data (), d_reference.size () * sizeof (float)), 0)
          << "shifted by " << shift << " floats, " << threads << " threads";
    }
}
