#include "support/gradient_check.h"

#include "common/random.h"
#include <pcl/symmatch/nn/layers.h>

#include <gtest/gtest.h>

#include <vector>

using namespace pcl::symmatch;
using pcl::symmatch::test::expectGradientMatches;
using pcl::symmatch::test::randomMatrix;
using Matrix = MatrixT<double>;

namespace {

// A fixed random linear functional of a layer's output, so that every output component
// contributes to the checked gradient.
double
project (const Matrix& out, const Matrix& weights)
{
  return (out.array () * weights.array ()).sum ();
}

}  // namespace

TEST (Layers, LinearGradients)
{
  Random random (1);
  Matrix x = randomMatrix<Matrix> (7, 5, random);
  std::vector<double> params (4 * 5 + 4);
  for (double& p : params)
    p = random.uniform (-1, 1);
  const Matrix w = randomMatrix<Matrix> (7, 4, random);
  const auto view = [&] {
    return LinearView<double>{Eigen::Map<const RowMatrixT<double>> (params.data (), 4, 5),
                              Eigen::Map<const VectorT<double>> (params.data () + 20, 4)};
  };
  const auto f = [&] {
    Matrix z;
    linearForward (x, view (), z);
    return project (z, w);
  };
  std::vector<double> grads (params.size (), 0.0);
  LinearGrad<double> grad{Eigen::Map<RowMatrixT<double>> (grads.data (), 4, 5),
                          Eigen::Map<VectorT<double>> (grads.data () + 20, 4)};
  Matrix dx;
  linearBackward (x, w, view (), grad, &dx);
  expectGradientMatches (params.data (), params.size (), f, grads.data ());
  expectGradientMatches (x.data (), x.size (), f, dx.data ());

  // Gradients accumulate: a second backward doubles them.
  linearBackward<double> (x, w, view (), grad, nullptr);
  std::vector<double> twice = grads;
  linearBackward<double> (x, w, view (), grad, nullptr);
  for (std::size_t i = 0; i < grads.size (); ++i)
    EXPECT_NEAR (grads[i] - twice[i], twice[i] / 2.0, 1e-12);
}

TEST (Layers, BatchNormReluGradients)
{
  Random random (2);
  Matrix z = randomMatrix<Matrix> (9, 4, random, -2, 2);
  std::vector<double> params{1.5, 0.7, -0.4, 1.1, 0.2, -0.3, 0.5, 0.05};  // scale, shift
  const Matrix w = randomMatrix<Matrix> (9, 4, random);
  const auto view = [&] {
    return BatchNormView<double>{Eigen::Map<const VectorT<double>> (params.data (), 4),
                                 Eigen::Map<const VectorT<double>> (params.data () + 4, 4)};
  };
  const std::vector<double> bias_values{0.3, -2.0, 0.0, 5.0};
  const Eigen::Map<const VectorT<double>> bias (bias_values.data (), 4);
  const auto f = [&] {
    BatchNormCache<double> cache;
    cache.normalized = z;
    batchNormReluForward (bias, view (), cache, 2);
    return project (cache.activation, w);
  };
  BatchNormCache<double> cache;
  cache.normalized = z;
  batchNormReluForward (bias, view (), cache, 2);
  // The batch statistics are PyTorch's: the normalised columns have mean 0, variance ~1.
  for (int c = 0; c < 4; ++c) {
    EXPECT_NEAR (cache.normalized.col (c).mean (), 0.0, 1e-12);
    EXPECT_NEAR (cache.mean[c], z.col (c).mean () + bias_values[c], 1e-12);  // the mean of z + bias
    EXPECT_NEAR (cache.normalized.col (c).squaredNorm () / 9.0, cache.var[c] / (cache.var[c] + 1e-5), 1e-12);
  }
  std::vector<double> grads (8, 0.0);
  BatchNormGrad<double> grad{Eigen::Map<VectorT<double>> (grads.data (), 4),
                             Eigen::Map<VectorT<double>> (grads.data () + 4, 4)};
  cache.activation = w;  // the gradient w.r.t. the activation, replaced by the one w.r.t. z
  batchNormReluBackward (cache, view (), grad, 2);
  expectGradientMatches (params.data (), params.size (), f, grads.data ());
  expectGradientMatches (z.data (), z.size (), f, cache.normalized.data ());
}

TEST (Layers, BatchNormInferenceUsesRunningStatistics)
{
  Random random (3);
  Matrix z = randomMatrix<Matrix> (6, 3, random);
  const std::vector<double> params{2.0, 1.0, 0.5, 0.1, -0.2, 0.3};
  const std::vector<double> stats{0.5, -0.1, 0.0, 4.0, 0.25, 1.0};
  BatchNormView<double> view{Eigen::Map<const VectorT<double>> (params.data (), 3),
                             Eigen::Map<const VectorT<double>> (params.data () + 3, 3)};
  const std::vector<double> bias{0.25, 0.0, -1.0};
  Matrix out = z;
  batchNormReluInference (out, Eigen::Map<const VectorT<double>> (bias.data (), 3), view,
                          Eigen::Map<const VectorT<double>> (stats.data (), 3),
                          Eigen::Map<const VectorT<double>> (stats.data () + 3, 3), 1);
  for (int i = 0; i < 6; ++i)
    for (int c = 0; c < 3; ++c) {
      const double expected =
          params[c] * (z (i, c) + bias[c] - stats[c]) / std::sqrt (stats[3 + c] + 1e-5) + params[3 + c];
      EXPECT_NEAR (out (i, c), std::max (expected, 0.0), 1e-12);
    }
}

TEST (Layers, RunningStatisticsFollowPyTorch)
{
  Random random (4);
  Matrix z = randomMatrix<Matrix> (5, 2, random);
  const std::vector<double> params{1, 1, 0, 0};
  BatchNormView<double> view{Eigen::Map<const VectorT<double>> (params.data (), 2),
                             Eigen::Map<const VectorT<double>> (params.data () + 2, 2)};
  const std::vector<double> zero{0, 0};
  BatchNormCache<double> cache;
  cache.normalized = z;
  batchNormReluForward (Eigen::Map<const VectorT<double>> (zero.data (), 2), view, cache, 1);
  const Matrix& original = z;
  std::vector<double> running{0, 0, 1, 1};
  BatchNormStats<double> stats{Eigen::Map<VectorT<double>> (running.data (), 2),
                               Eigen::Map<VectorT<double>> (running.data () + 2, 2)};
  updateRunningStats (cache, stats);
  for (int c = 0; c < 2; ++c) {
    const double mean = original.col (c).mean ();
    const double unbiased = (original.col (c).array () - mean).square ().sum () / 4.0;
    EXPECT_NEAR (running[c], 0.1 * mean, 1e-12);
    EXPECT_NEAR (running[2 + c], 0.9 + 0.1 * unbiased, 1e-12);
  }
}

TEST (Layers, NormalizeRowsGradients)
{
  Random random (5);
  Matrix x = randomMatrix<Matrix> (6, 4, random);
  const Matrix w = randomMatrix<Matrix> (6, 4, random);
  const auto f = [&] {
    Matrix y;
    normalizeRows (x, y);
    return project (y, w);
  };
  Matrix y, dx;
  normalizeRows (x, y);
  for (int i = 0; i < 6; ++i)
    EXPECT_NEAR (y.row (i).norm (), 1.0, 1e-12);
  normalizeRowsBackward (x, y, w, dx);
  expectGradientMatches (x.data (), x.size (), f, dx.data ());

  // A zero row stays finite (PyTorch's clamp of the norm).
  Matrix zero = Matrix::Zero (1, 3), out;
  normalizeRows (zero, out);
  EXPECT_TRUE (out.allFinite ());
}
