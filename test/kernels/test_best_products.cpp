#include "common/random.h"
#include "kernels/best_products.h"
#include "support/gradient_check.h"

#include <gtest/gtest.h>

#include <limits>

using namespace pcl::symmatch;

TEST (BestProducts, AreThoseOfABruteForceScanAcrossBlocksAndThreads)
{
  Random random (4);
  // More queries than one block of them and more points than one block of points.
  const Eigen::MatrixXf points = test::randomMatrix<Eigen::MatrixXf> (2 * 1024 + 7, 20, random);
  const Eigen::MatrixXf queries = test::randomMatrix<Eigen::MatrixXf> (3 * 128 + 5, 20, random);
  const Eigen::VectorXf offsets = 0.5f * points.rowwise ().squaredNorm ();
  for (const float* offset : {static_cast<const float*> (nullptr), offsets.data ()})
    for (int threads : {1, 2, 3}) {
      Eigen::VectorXf best;
      std::vector<int> index;
      bestProducts (queries, points, offset, best, &index, threads);
      ASSERT_EQ (best.size (), queries.rows ());
      ASSERT_EQ (index.size (), std::size_t (queries.rows ()));
      for (Eigen::Index i = 0; i < queries.rows (); ++i) {
        double top = -std::numeric_limits<double>::infinity ();
        for (Eigen::Index j = 0; j < points.rows (); ++j)
          top = std::max (top, queries.row (i).cast<double> ().dot (points.row (j).cast<double> ()) -
                                   (offset ? double (offset[j]) : 0.0));
        EXPECT_NEAR (best[i], top, 1e-4 * (1 + std::abs (top))) << "query " << i << ", threads " << threads;
        const int j = index[std::size_t (i)];
        ASSERT_GE (j, 0);
        ASSERT_LT (j, points.rows ());
        // The index gives the value returned.
        EXPECT_NEAR (queries.row (i).dot (points.row (j)) - (offset ? offset[j] : 0.0f), best[i],
                     1e-4f * (1 + std::abs (best[i])));
      }
      // On any thread count the same bits; without the index (products in the other layout)
      // the same values up to rounding.
      Eigen::VectorXf serial, alone, alone_serial;
      std::vector<int> serial_index;
      bestProducts (queries, points, offset, serial, &serial_index, 1);
      EXPECT_EQ (serial, best);
      EXPECT_EQ (serial_index, index);
      bestProducts (queries, points, offset, alone, nullptr, threads);
      bestProducts (queries, points, offset, alone_serial, nullptr, 1);
      EXPECT_EQ (alone, alone_serial);
      EXPECT_LT ((alone - best).cwiseAbs ().maxCoeff (), 1e-4f);
    }
}

TEST (BestProducts, TiesGoToTheLowestIndexAndRowBlocksAreOperands)
{
  Random random (8);
  Eigen::MatrixXf points = test::randomMatrix<Eigen::MatrixXf> (1500, 8, random);
  points.row (1200) = points.row (30);  // a duplicate in another block of points: the first wins
  // Each query is a point: it is its own nearest, the largest q.p - |p|^2 / 2.
  const Eigen::MatrixXf queries = points.middleRows (25, 10);
  const Eigen::VectorXf offsets = 0.5f * points.rowwise ().squaredNorm ();
  Eigen::VectorXf best;
  std::vector<int> index;
  bestProducts (queries.middleRows (5, 5), points, offsets.data (), best, &index, 2);
  ASSERT_EQ (index.size (), 5u);
  EXPECT_EQ (index, (std::vector<int>{30, 31, 32, 33, 34}));
  Eigen::VectorXf whole;
  std::vector<int> whole_index;
  bestProducts (queries, points, offsets.data (), whole, &whole_index, 2);
  EXPECT_EQ (best, whole.segment (5, 5));
  EXPECT_EQ (index, std::vector<int> (whole_index.begin () + 5, whole_index.end ()));
}
