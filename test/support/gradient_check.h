#pragma once

#include "common/random.h"

#include <Eigen/Core>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>

namespace pcl {
namespace symmatch {
namespace test {

/** \brief Central finite differences of f at the n scalars x[0..n), compared with the
 * analytic gradient; passes when every component agrees to atol + rtol * max |gradient|.
 */
inline void
expectGradientMatches (double* x, std::size_t n, const std::function<double ()>& f, const double* analytic,
                       double step = 1e-6, double rtol = 1e-5, double atol = 1e-8)
{
  double scale = 0;
  for (std::size_t i = 0; i < n; ++i)
    scale = std::max (scale, std::abs (analytic[i]));
  std::size_t failures = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double saved = x[i];
    x[i] = saved + step;
    const double plus = f ();
    x[i] = saved - step;
    const double minus = f ();
    x[i] = saved;
    const double numeric = (plus - minus) / (2 * step);
    if (std::abs (numeric - analytic[i]) > atol + rtol * scale && failures++ < 5)
      ADD_FAILURE () << "component " << i << ": analytic " << analytic[i] << ", numeric " << numeric
                     << " (gradient scale " << scale << ")";
  }
  EXPECT_EQ (failures, 0u) << "of " << n << " components";
}

/** \brief A matrix of uniform values in [low, high) from a seeded stream. */
template <typename Matrix>
Matrix
randomMatrix (Eigen::Index rows, Eigen::Index cols, Random& random, double low = -1, double high = 1)
{
  Matrix m (rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j)
      m (i, j) = typename Matrix::Scalar (random.uniform (low, high));
  return m;
}

}  // namespace test
}  // namespace symmatch
}  // namespace pcl
