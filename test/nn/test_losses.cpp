#include "support/gradient_check.h"

#include "common/random.h"
#include <pcl/symmatch/nn/losses.h>
#include <pcl/symmatch/nn/soft_map.h>

#include <gtest/gtest.h>

#include <functional>

using namespace pcl::symmatch;
using pcl::symmatch::test::expectGradientMatches;
using pcl::symmatch::test::randomMatrix;
using Matrix = MatrixT<double>;
using RowMatrix = RowMatrixT<double>;

namespace {

// A random row-stochastic matrix, like a soft map.
RowMatrix
randomSoftMap (Eigen::Index rows, Eigen::Index cols, Random& random)
{
  RowMatrix s = randomMatrix<RowMatrix> (rows, cols, random, 0.05, 1.0);
  for (Eigen::Index i = 0; i < rows; ++i)
    s.row (i) /= s.row (i).sum ();
  return s;
}

// The dense 0/1 matrix of an index map: row i has a one at map[i].
RowMatrix
dense (const std::vector<int>& map, Eigen::Index cols)
{
  RowMatrix t = RowMatrix::Zero (Eigen::Index (map.size ()), cols);
  for (std::size_t i = 0; i < map.size (); ++i)
    t (Eigen::Index (i), map[i]) = 1;
  return t;
}

}  // namespace

TEST (NnLoss, HandComputedCase)
{
  // Y = {(0,0,0), (1,0,0)}; X's point 0 maps half to each, truth is Y's point 1: the soft
  // image is (0.5,0,0), residual 0.5^2. X's point 1 maps fully to point 0, truth point 0: 0.
  RowMatrix s (2, 2);
  s << 0.5, 0.5, 1.0, 0.0;
  Matrix points_y (2, 3);
  points_y << 0, 0, 0, 1, 0, 0;
  EXPECT_DOUBLE_EQ (nnLoss (s, points_y, {1, 0}), 0.25);
  EXPECT_DOUBLE_EQ (nnLoss (s, points_y, {1, 1}), 0.25 + 1.0);
}

TEST (NnLoss, GradientMatchesFiniteDifferences)
{
  Random random (3);
  RowMatrix s = randomSoftMap (7, 6, random);
  const Matrix points_y = randomMatrix<Matrix> (6, 3, random);
  const std::vector<int> map{0, 5, 2, 2, 1, 3, 4};
  RowMatrix ds = RowMatrix::Zero (7, 6);
  nnLoss (s, points_y, map, &ds, 0.7);
  expectGradientMatches (
      s.data (), s.size (), [&] { return 0.7 * nnLoss (s, points_y, map); }, ds.data ());
}

TEST (NnLoss, RejectsMismatchedSizes)
{
  const RowMatrix s = RowMatrix::Constant (3, 4, 0.25);
  const Matrix points_y = Matrix::Zero (4, 3);
  EXPECT_TRUE (std::isnan (nnLoss (s, points_y, {0, 1})));     // one map entry short
  EXPECT_TRUE (std::isnan (nnLoss (s, points_y, {0, 1, 4})));  // index outside Y
  EXPECT_TRUE (std::isnan (nnLoss (s, Matrix (Matrix::Zero (5, 3)), {0, 1, 2})));
}

TEST (LikelihoodLoss, HandComputedCase)
{
  // Row 0 puts 0.25 on its true point 1, row 1 puts 1 on its true point 0.
  RowMatrix s (2, 2);
  s << 0.75, 0.25, 1.0, 0.0;
  EXPECT_DOUBLE_EQ (likelihoodLoss (s, {1, 0}), -std::log (0.25));
  EXPECT_DOUBLE_EQ (likelihoodLoss (s, {0, 0}), -std::log (0.75));
}

TEST (LikelihoodLoss, GradientMatchesFiniteDifferences)
{
  Random random (5);
  RowMatrix s = randomSoftMap (7, 6, random);
  const std::vector<int> map{0, 5, 2, 2, 1, 3, 4};
  RowMatrix ds = RowMatrix::Constant (7, 6, 0.5);  // the gradient is added to what is there
  likelihoodLoss (s, map, &ds, 0.7);
  ds.array () -= 0.5;
  expectGradientMatches (
      s.data (), s.size (), [&] { return 0.7 * likelihoodLoss (s, map); }, ds.data ());
}

TEST (LikelihoodLoss, GradientThroughTheSoftMapMatchesFiniteDifferences)
{
  // Through the softmax the gradient is S - T at each row: bounded, however small S[i, T(i)].
  Random random (6);
  Matrix phi_x = randomMatrix<Matrix> (5, 4, random), phi_y = randomMatrix<Matrix> (6, 4, random);
  const std::vector<int> map{1, 0, 5, 3, 3};
  const double tau = 0.3;
  const auto loss = [&] {
    RowMatrix s;
    softMap (phi_x, phi_y, tau, s);
    return likelihoodLoss (s, map);
  };
  RowMatrix s, ds = RowMatrix::Zero (5, 6);
  softMap (phi_x, phi_y, tau, s);
  likelihoodLoss (s, map, &ds);
  Matrix d_phi_x = Matrix::Zero (5, 4), d_phi_y = Matrix::Zero (6, 4);
  softMapBackward (phi_x, phi_y, s, tau, ds, d_phi_x, d_phi_y);
  expectGradientMatches (phi_x.data (), phi_x.size (), loss, d_phi_x.data ());
  expectGradientMatches (phi_y.data (), phi_y.size (), loss, d_phi_y.data ());
}

TEST (LikelihoodLoss, ZeroWeightOnTheTruePointGivesAFiniteLoss)
{
  RowMatrix s (1, 2);
  s << 1.0, 0.0;
  RowMatrix ds = RowMatrix::Zero (1, 2);
  const double loss = likelihoodLoss (s, {1}, &ds);
  EXPECT_TRUE (std::isfinite (loss));
  EXPECT_GT (loss, 700.0);  // -log of the smallest normal double, about 708
  EXPECT_TRUE (ds.allFinite ());
}

TEST (LikelihoodLoss, RejectsMismatchedSizes)
{
  const RowMatrix s = RowMatrix::Constant (3, 4, 0.25);
  EXPECT_TRUE (std::isnan (likelihoodLoss (s, {0, 1})));      // one map entry short
  EXPECT_TRUE (std::isnan (likelihoodLoss (s, {0, 1, 4})));   // index outside Y
  EXPECT_TRUE (std::isnan (likelihoodLoss (s, {0, 1, -2})));  // -1 is "no partner", -2 nothing
}

TEST (MatchLosses, PointsWithoutAPartnerAreNotCounted)
{
  // -1 in the ground truth: a point of a partial X whose partner Y lacks. Both losses are those
  // of the other rows alone, and their gradients leave its row untouched.
  Random random (8);
  RowMatrix s = randomSoftMap (7, 6, random);
  const Matrix points_y = randomMatrix<Matrix> (6, 3, random);
  const std::vector<int> map{0, -1, 2, 2, -1, 3, 4};
  std::vector<int> kept_map;
  RowMatrix kept (5, 6);
  for (std::size_t i = 0; i < map.size (); ++i)
    if (map[i] >= 0) {
      kept.row (Eigen::Index (kept_map.size ())) = s.row (Eigen::Index (i));
      kept_map.push_back (map[i]);
    }
  EXPECT_DOUBLE_EQ (likelihoodLoss (s, map), likelihoodLoss (kept, kept_map));
  EXPECT_DOUBLE_EQ (nnLoss (s, points_y, map), nnLoss (kept, points_y, kept_map));
  RowMatrix d_likelihood = RowMatrix::Zero (7, 6), d_nn = RowMatrix::Zero (7, 6);
  likelihoodLoss (s, map, &d_likelihood, 0.7);
  nnLoss (s, points_y, map, &d_nn, 0.7);
  for (Eigen::Index i : {1, 4}) {
    EXPECT_TRUE (d_likelihood.row (i).isZero (0.0));
    EXPECT_TRUE (d_nn.row (i).isZero (0.0));
  }
  expectGradientMatches (
      s.data (), s.size (), [&] { return 0.7 * likelihoodLoss (s, map); }, d_likelihood.data ());
  expectGradientMatches (
      s.data (), s.size (), [&] { return 0.7 * nnLoss (s, points_y, map); }, d_nn.data ());
}

TEST (CommSupLoss, EqualsTheDenseFormula)
{
  Random random (4);
  const RowMatrix s = randomSoftMap (6, 5, random);
  // A permutation on X and a many-to-one map on Y: the gathers must equal the products.
  const std::vector<int> sym_x{3, 4, 5, 0, 1, 2}, sym_y{1, 0, 3, 2, 2};
  const RowMatrix a = dense (sym_x, 6) * s - s * dense (sym_y, 5);
  EXPECT_NEAR (commSupLoss (s, sym_x, sym_y), a.norm (), 1e-14);
}

TEST (CommSupLoss, HandComputedCase)
{
  // Two points each, both symmetries swap them. S = [[1,0],[0,1]] commutes: loss 0.
  // S = [[1,0],[1,0]]: T S = S, S T = [[0,1],[0,1]], difference has four entries of +-1: loss 2.
  RowMatrix s (2, 2);
  s << 1, 0, 0, 1;
  EXPECT_DOUBLE_EQ (commSupLoss (s, {1, 0}, {1, 0}), 0.0);
  s << 1, 0, 1, 0;
  EXPECT_DOUBLE_EQ (commSupLoss (s, {1, 0}, {1, 0}), 2.0);
}

TEST (CommSupLoss, GradientMatchesFiniteDifferences)
{
  Random random (5);
  RowMatrix s = randomSoftMap (6, 5, random);
  const std::vector<int> sym_x{3, 4, 5, 0, 1, 1}, sym_y{1, 0, 3, 2, 4};
  RowMatrix ds = RowMatrix::Zero (6, 5);
  commSupLoss (s, sym_x, sym_y, &ds, 1.3, 2);
  expectGradientMatches (
      s.data (), s.size (), [&] { return 1.3 * commSupLoss (s, sym_x, sym_y); }, ds.data ());
}

TEST (CommSupLoss, PointsWithoutASymmetricPartnerAreNotCounted)
{
  // -1 in sym_x: a point of a partial X whose mirror partner was cut away; its row of A is
  // left out, and the gradient is that of the rows kept.
  Random random (9);
  RowMatrix s = randomSoftMap (6, 5, random);
  const std::vector<int> sym_x{3, -1, 5, 0, -1, 2}, sym_y{1, 0, 3, 2, 4};
  std::vector<int> full_x = sym_x;
  full_x[1] = 1;  // any index: the row is dropped below
  full_x[4] = 4;
  RowMatrix a = dense (full_x, 6) * s - s * dense (sym_y, 5);
  a.row (1).setZero ();
  a.row (4).setZero ();
  EXPECT_NEAR (commSupLoss (s, sym_x, sym_y), a.norm (), 1e-14);
  RowMatrix ds = RowMatrix::Zero (6, 5);
  commSupLoss (s, sym_x, sym_y, &ds, 1.3, 2);
  expectGradientMatches (
      s.data (), s.size (), [&] { return 1.3 * commSupLoss (s, sym_x, sym_y); }, ds.data ());
  // Y, the whole cloud, must give every point a partner.
  EXPECT_TRUE (std::isnan (commSupLoss (s, {3, 4, 5, 0, 1, 2}, {1, 0, -1, 2, 4})));
}

TEST (CommUnsLoss, AllRowsGiveTheExactLoss)
{
  Random random (6);
  const RowMatrix s1 = randomSoftMap (6, 6, random), s2 = randomSoftMap (6, 5, random),
                  s3 = randomSoftMap (5, 5, random);
  const double exact = (s1 * s2 - s2 * s3).norm ();
  EXPECT_NEAR (commUnsLoss (s1, {0, 1, 2, 3, 4, 5}, s2, s3), exact, 1e-14);
  // Row order does not matter.
  RowMatrix shuffled (6, 6);
  const std::vector<int> order{4, 2, 0, 5, 1, 3};
  for (int k = 0; k < 6; ++k)
    shuffled.row (k) = s1.row (order[k]);
  EXPECT_NEAR (commUnsLoss (shuffled, order, s2, s3), exact, 1e-14);
}

TEST (CommUnsLoss, GradientMatchesFiniteDifferences)
{
  Random random (7);
  RowMatrix s1 = randomSoftMap (6, 6, random), s2 = randomSoftMap (6, 5, random), s3 = randomSoftMap (5, 5, random);
  for (const std::vector<int>& rows : {std::vector<int>{0, 1, 2, 3, 4, 5}, std::vector<int>{4, 1}}) {
    RowMatrix s1_rows (rows.size (), 6);
    for (std::size_t k = 0; k < rows.size (); ++k)
      s1_rows.row (k) = s1.row (rows[k]);
    RowMatrix d1 = RowMatrix::Zero (s1_rows.rows (), 6), d2 = RowMatrix::Zero (6, 5), d3 = RowMatrix::Zero (5, 5);
    CommUnsGrad<double> grad{d1, d2, d3};
    commUnsLoss (s1_rows, rows, s2, s3, &grad, 0.2, 2);
    const auto f = [&] { return 0.2 * commUnsLoss (s1_rows, rows, s2, s3); };
    expectGradientMatches (s1_rows.data (), s1_rows.size (), f, d1.data ());
    expectGradientMatches (s2.data (), s2.size (), f, d2.data ());
    expectGradientMatches (s3.data (), s3.size (), f, d3.data ());
  }
}

TEST (CommUnsLoss, SampledRowsEstimateTheExactLossWithoutBias)
{
  // Squared, the row estimate is unbiased: averaged over every subset of r rows it equals
  // |A|_F^2 exactly. Check that by enumerating all subsets of a small case.
  Random random (8);
  const int n = 8, r = 3;
  const RowMatrix s1 = randomSoftMap (n, n, random), s2 = randomSoftMap (n, 7, random),
                  s3 = randomSoftMap (7, 7, random);
  const double exact = (s1 * s2 - s2 * s3).norm ();
  double sum_sq = 0, sum = 0;
  int subsets = 0;
  std::vector<int> rows (r);
  std::function<void (int, int)> enumerate = [&] (int first, int depth) {
    if (depth == r) {
      RowMatrix s1_rows (r, n);
      for (int k = 0; k < r; ++k)
        s1_rows.row (k) = s1.row (rows[k]);
      const double value = commUnsLoss (s1_rows, rows, s2, s3);
      sum_sq += value * value;
      sum += value;
      ++subsets;
      return;
    }
    for (int i = first; i < n; ++i) {
      rows[depth] = i;
      enumerate (i + 1, depth + 1);
    }
  };
  enumerate (0, 0);
  ASSERT_EQ (subsets, 56);
  EXPECT_NEAR (sum_sq / subsets, exact * exact, 1e-12 * exact * exact);
  // The root of an unbiased estimate is biased low (Jensen), here by a few percent at r = 3/8.
  EXPECT_LE (sum / subsets, exact);
  EXPECT_GT (sum / subsets, 0.9 * exact);
}

TEST (CommUnsLoss, EstimatorOnEmbeddingsOfSmallClouds)
{
  // On soft maps of real embeddings the estimate from random rows, as training draws them,
  // averages to the exact loss: squared within 1%, and its root within 2%.
  Random random (9);
  const int n = 60, r = 12, k = 5;
  const auto unit_rows = [&] (int rows) {
    Matrix phi = randomMatrix<Matrix> (rows, k, random);
    return Matrix (phi.rowwise ().normalized ());
  };
  const Matrix phi_x = unit_rows (n), phi_y = unit_rows (n), phi_yf = unit_rows (n);
  Matrix phi_xf = phi_x;
  phi_xf.col (0) = -phi_xf.col (0);
  RowMatrix s1, s2, s3;
  softMap (phi_xf, phi_x, 0.3, s1);
  softMap (phi_x, phi_y, 0.3, s2);
  softMap (phi_y, phi_yf, 0.3, s3);
  const double exact = (s1 * s2 - s2 * s3).norm ();
  const int draws = 4000;
  double sum_sq = 0, sum = 0;
  for (int d = 0; d < draws; ++d) {
    const std::vector<int> rows = random.sampleWithoutReplacement (n, r);
    RowMatrix s1_rows (r, n);
    for (int q = 0; q < r; ++q)
      s1_rows.row (q) = s1.row (rows[q]);
    const double value = commUnsLoss (s1_rows, rows, s2, s3);
    sum_sq += value * value;
    sum += value;
  }
  EXPECT_NEAR (sum_sq / draws, exact * exact, 0.01 * exact * exact);
  EXPECT_NEAR (sum / draws, exact, 0.02 * exact);
}

TEST (CommLosses, RejectMismatchedSizes)
{
  const RowMatrix s = RowMatrix::Constant (3, 4, 0.25), s_yy = RowMatrix::Constant (4, 4, 0.25);
  EXPECT_TRUE (std::isnan (commSupLoss (s, {0, 1}, {0, 1, 2, 3})));
  EXPECT_TRUE (std::isnan (commSupLoss (s, {0, 1, 3}, {0, 1, 2, 3})));
  const RowMatrix rows = RowMatrix::Constant (2, 3, 1.0 / 3);
  EXPECT_TRUE (std::isnan (commUnsLoss (rows, {0, 5}, s, s_yy)));  // row index outside X
  EXPECT_TRUE (std::isnan (commUnsLoss (rows, {0}, s, s_yy)));     // one index for two rows
  EXPECT_TRUE (std::isnan (commUnsLoss (rows, {0, 1}, s, s)));     // S_YYf of the wrong size
}

namespace {

// Rows of unit length, as the network's embeddings are.
Matrix
unitRows (Eigen::Index rows, Eigen::Index cols, Random& random)
{
  Matrix m = randomMatrix<Matrix> (rows, cols, random);
  m.rowwise ().normalize ();
  return m;
}

}  // namespace

TEST (TurnLoss, HandComputedCase)
{
  // Y: the two axes. X lies on Y's rows (D = 0); its turned copy is 60 degrees from the
  // nearest of them (D = 2 - 2 cos 60 = 1): with margin 1.5 the gap is 0.5, over 2 points.
  Matrix phi_y (2, 2), phi_x (2, 2), turned (2, 2);
  phi_y << 1, 0, 0, 1;
  phi_x = phi_y;
  const double c = 0.5, s = std::sqrt (3.0) / 2;
  turned << c, -s, -s, c;
  EXPECT_NEAR (turnLoss (phi_x, turned, phi_y, 1.5), 2 * 0.5, 1e-12);
  // A margin the turned copy already keeps: no loss and no gradient.
  Matrix d_x = Matrix::Zero (2, 2), d_t = Matrix::Zero (2, 2), d_y = Matrix::Zero (2, 2);
  EXPECT_EQ (turnLoss (phi_x, turned, phi_y, 0.9, &d_x, &d_t, &d_y), 0.0);
  EXPECT_EQ (d_x.norm () + d_t.norm () + d_y.norm (), 0.0);
}

TEST (TurnLoss, GradientMatchesFiniteDifferences)
{
  Random random (11);
  Matrix phi_x = unitRows (6, 4, random), turned = unitRows (6, 4, random), phi_y = unitRows (5, 4, random);
  const double margin = 3.0, weight = 0.7;  // a margin no random embedding keeps: the loss acts
  const auto loss = [&] { return weight * turnLoss (phi_x, turned, phi_y, margin); };
  Matrix d_x = Matrix::Zero (6, 4), d_t = Matrix::Zero (6, 4), d_y = Matrix::Zero (5, 4);
  ASSERT_GT (turnLoss (phi_x, turned, phi_y, margin, &d_x, &d_t, &d_y, weight), 0.0);
  expectGradientMatches (phi_x.data (), phi_x.size (), loss, d_x.data ());
  expectGradientMatches (turned.data (), turned.size (), loss, d_t.data ());
  expectGradientMatches (phi_y.data (), phi_y.size (), loss, d_y.data ());
}

TEST (TurnLoss, RejectsMismatchedSizes)
{
  Random random (12);
  const Matrix a = unitRows (4, 3, random), b = unitRows (5, 3, random), c = unitRows (4, 2, random);
  EXPECT_TRUE (std::isnan (turnLoss (a, b, b, 0.2)));  // the turned copy has other points
  EXPECT_TRUE (std::isnan (turnLoss (a, a, c, 0.2)));  // Y of another embedding size
  Matrix small = Matrix::Zero (3, 3), d_t = Matrix::Zero (4, 3), d_y = Matrix::Zero (5, 3);
  EXPECT_TRUE (std::isnan (turnLoss (a, a, b, 0.2, &small, &d_t, &d_y)));
}
