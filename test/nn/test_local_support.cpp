#include "support/gradient_check.h"

#include "common/random.h"
#include <pcl/symmatch/nn/local_support.h>

#include <gtest/gtest.h>

using namespace pcl::symmatch;
using pcl::symmatch::test::randomMatrix;

namespace {

using Directions = Eigen::Map<const RowMatrixT<double>>;

/** \brief localSupport by its definition: every pair of points of a cloud. */
MatrixT<double>
bruteForce (const MatrixT<double>& points, const std::vector<int>& offsets, double radius,
            const RowMatrixT<double>& weight)
{
  MatrixT<double> support = MatrixT<double>::Zero (points.rows (), weight.rows ());
  for (std::size_t b = 0; b + 1 < offsets.size (); ++b)
    for (int i = offsets[b]; i < offsets[b + 1]; ++i)
      for (int j = offsets[b]; j < offsets[b + 1]; ++j)
        if ((points.row (j) - points.row (i)).norm () <= radius)
          for (Eigen::Index c = 0; c < weight.rows (); ++c)
            support (i, c) = std::max (support (i, c), weight.row (c).dot (points.row (j) - points.row (i)));
  return support;
}

}  // namespace

TEST (LocalSupport, IsTheSupportFunctionOfEachBallWithinItsCloud)
{
  Random random (5);
  const std::vector<int> offsets{0, 60, 61, 150};  // a cloud of one point among them
  const MatrixT<double> points = randomMatrix<MatrixT<double>> (150, 3, random, -2, 3);
  const RowMatrixT<double> weight = randomMatrix<RowMatrixT<double>> (7, 3, random);
  for (const double radius : {0.3, 1.1, 10.0}) {
    MatrixT<double> support;
    Eigen::MatrixXi argmax;
    localSupport (points, offsets, radius, Directions (weight.data (), 7, 3), support, &argmax);
    const MatrixT<double> expected = bruteForce (points, offsets, radius, weight);
    ASSERT_EQ (support.rows (), 150);
    EXPECT_LT ((support - expected).cwiseAbs ().maxCoeff (), 1e-12) << radius;
    // The winners: in the point's cloud and ball, and giving the maximum.
    for (std::size_t b = 0; b + 1 < offsets.size (); ++b)
      for (int i = offsets[b]; i < offsets[b + 1]; ++i)
        for (Eigen::Index c = 0; c < 7; ++c) {
          const int j = argmax (i, c);
          ASSERT_GE (j, offsets[b]);
          ASSERT_LT (j, offsets[b + 1]);
          EXPECT_LE ((points.row (j) - points.row (i)).norm (), radius);
          EXPECT_NEAR (weight.row (c).dot (points.row (j) - points.row (i)), support (i, c), 1e-12);
        }
    EXPECT_TRUE (support.row (60).isZero ()) << "a point alone supports nothing";
    if (radius == 0.3)
      EXPECT_GT ((support.array () == 0).count (), 0) << "some balls hold only their centre";
  }
}

TEST (LocalSupport, DependsNeitherOnWhereTheCloudIsNorOnThreads)
{
  Random random (6);
  const MatrixT<double> points = randomMatrix<MatrixT<double>> (400, 3, random);
  const RowMatrixT<double> weight = randomMatrix<RowMatrixT<double>> (16, 3, random);
  const Directions directions (weight.data (), 16, 3);
  MatrixT<double> one, two, moved;
  localSupport (points, {0, 400}, 0.35, directions, one, nullptr, 1);
  localSupport (points, {0, 400}, 0.35, directions, two, nullptr, 2);
  EXPECT_TRUE (one.cwiseEqual (two).all ());
  // Moved by a whole number of cells and more, the neighbourhoods are the same balls.
  const MatrixT<double> shifted = points.rowwise () + Eigen::RowVector3d (100.0, -3.5, 0.25);
  localSupport (shifted, {0, 400}, 0.35, directions, moved, nullptr, 2);
  EXPECT_LT ((moved - one).cwiseAbs ().maxCoeff (), 1e-9);
}

TEST (LocalSupport, GradientMatchesFiniteDifferences)
{
  Random random (8);
  const std::vector<int> offsets{0, 20, 45};
  MatrixT<double> points = randomMatrix<MatrixT<double>> (45, 3, random);
  RowMatrixT<double> weight = randomMatrix<RowMatrixT<double>> (5, 3, random);
  const MatrixT<double> projection = randomMatrix<MatrixT<double>> (45, 5, random);
  const auto loss = [&] {
    MatrixT<double> support;
    localSupport (points, offsets, 0.8, Directions (weight.data (), 5, 3), support);
    return (support.array () * projection.array ()).sum ();
  };
  MatrixT<double> support;
  Eigen::MatrixXi argmax;
  localSupport (points, offsets, 0.8, Directions (weight.data (), 5, 3), support, &argmax);
  RowMatrixT<double> d_weight = RowMatrixT<double>::Zero (5, 3);
  MatrixT<double> d_points = MatrixT<double>::Zero (45, 3);
  Eigen::Map<RowMatrixT<double>> d_weight_map (d_weight.data (), 5, 3);
  localSupportBackward (points, argmax, Directions (weight.data (), 5, 3), projection, d_weight_map, &d_points, 2);
  pcl::symmatch::test::expectGradientMatches (weight.data (), weight.size (), loss, d_weight.data ());
  pcl::symmatch::test::expectGradientMatches (points.data (), points.size (), loss, d_points.data ());
}

TEST (LocalSupport, CloudsOfAstronomicallyManyCellsStayExact)
{
  // Far more cells than an int64 counts: the far ones merge, and the result is still exact.
  Random random (9);
  MatrixT<double> points = randomMatrix<MatrixT<double>> (30, 3, random);
  points.row (29) << 1e300, -1e300, 5.0;
  points.row (28) = points.row (29) + Eigen::RowVector3d (0.0, 0.0, 1e-301);
  const RowMatrixT<double> weight = randomMatrix<RowMatrixT<double>> (4, 3, random);
  for (const double radius : {1e-290, 0.5}) {
    MatrixT<double> support;
    localSupport (points, {0, 30}, radius, Directions (weight.data (), 4, 3), support);
    EXPECT_LT ((support - bruteForce (points, {0, 30}, radius, weight)).cwiseAbs ().maxCoeff (), 1e-12) << radius;
  }
  // Floats at the ends of their range.
  MatrixT<float> wide = MatrixT<float>::Zero (3, 3);
  wide.row (0).setConstant (-3e38f);
  wide.row (1).setConstant (3e38f);
  wide (2, 0) = 3e38f;
  const RowMatrixT<float> up = RowMatrixT<float>::Ones (1, 3);
  MatrixT<float> support;
  localSupport (wide, {0, 3}, 1.0f, Eigen::Map<const RowMatrixT<float>> (up.data (), 1, 3), support);
  EXPECT_TRUE (support.isZero ());
}
