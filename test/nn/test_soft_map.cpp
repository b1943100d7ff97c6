#include "support/gradient_check.h"

#include "common/random.h"
#include <pcl/symmatch/nn/soft_map.h>

#include <gtest/gtest.h>

using namespace pcl::symmatch;
using pcl::symmatch::test::expectGradientMatches;
using pcl::symmatch::test::randomMatrix;
using Matrix = MatrixT<double>;
using RowMatrix = RowMatrixT<double>;

TEST (SoftMap, RowsAreTheSoftmaxOfInnerProducts)
{
  Random random (1);
  const Matrix phi_x = randomMatrix<Matrix> (5, 3, random), phi_y = randomMatrix<Matrix> (7, 3, random);
  RowMatrix s;
  softMap (phi_x, phi_y, 0.3, s, 2);
  ASSERT_EQ (s.rows (), 5);
  ASSERT_EQ (s.cols (), 7);
  for (int i = 0; i < 5; ++i) {
    double total = 0;
    for (int j = 0; j < 7; ++j)
      total += std::exp (phi_x.row (i).dot (phi_y.row (j)) / 0.3);
    for (int j = 0; j < 7; ++j)
      EXPECT_NEAR (s (i, j), std::exp (phi_x.row (i).dot (phi_y.row (j)) / 0.3) / total, 1e-14);
  }
}

TEST (SoftMap, HandComputedCase)
{
  // phi_x = [1 0], phi_y = {[1 0], [0 1]}, tau = 1: S = [e, 1] / (e + 1).
  Matrix phi_x (1, 2), phi_y (2, 2);
  phi_x << 1, 0;
  phi_y << 1, 0, 0, 1;
  RowMatrix s;
  softMap (phi_x, phi_y, 1.0, s);
  EXPECT_NEAR (s (0, 0), std::exp (1.0) / (std::exp (1.0) + 1.0), 1e-15);
  EXPECT_NEAR (s (0, 1), 1.0 / (std::exp (1.0) + 1.0), 1e-15);
}

TEST (SoftMap, FiniteForLargeLogits)
{
  // tau = 1e-4 on unit vectors gives logits of 1e4, far beyond exp's range in float.
  MatrixT<float> phi_x (2, 2), phi_y (3, 2);
  phi_x << 1, 0, 0, 1;
  phi_y << 1, 0, 0.6f, 0.8f, -1, 0;
  RowMatrixT<float> s;
  softMap (phi_x, phi_y, 1e-4f, s);
  ASSERT_TRUE (s.allFinite ());
  EXPECT_FLOAT_EQ (s (0, 0), 1.0f);  // a hard argmax in the limit
  EXPECT_FLOAT_EQ (s (1, 1), 1.0f);
  EXPECT_FLOAT_EQ (s.row (0).sum (), 1.0f);
  softMap (MatrixT<float> (phi_x * 1e3f), phi_y, 1.0f, s);  // unnormalised input, huge logits
  EXPECT_TRUE (s.allFinite ());
}

TEST (SoftMap, GradientsMatchFiniteDifferences)
{
  Random random (2);
  Matrix phi_x = randomMatrix<Matrix> (6, 4, random), phi_y = randomMatrix<Matrix> (5, 4, random);
  const RowMatrix w = randomMatrix<RowMatrix> (6, 5, random);
  const double tau = 0.3;
  const auto f = [&] {
    RowMatrix s;
    softMap (phi_x, phi_y, tau, s);
    return (s.array () * w.array ()).sum ();
  };
  RowMatrix s, ds = w;
  softMap (phi_x, phi_y, tau, s);
  Matrix d_x = Matrix::Zero (6, 4), d_y = Matrix::Zero (5, 4);
  softMapBackward (phi_x, phi_y, s, tau, ds, d_x, d_y, 2);
  expectGradientMatches (phi_x.data (), phi_x.size (), f, d_x.data ());
  expectGradientMatches (phi_y.data (), phi_y.size (), f, d_y.data ());
}
