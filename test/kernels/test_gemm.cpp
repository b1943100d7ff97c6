#include "common/random.h"
#include "kernels/gemm.h"

#include <gtest/gtest.h>

#include <omp.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <string>
#include <thread>
#include <vector>

using namespace pcl::symmatch;

namespace {

using Matrix = Eigen::MatrixXf;
using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

Matrix
randomMatrix (Eigen::Index rows, Eigen::Index cols, unsigned seed)
{
  std::srand (seed);
  return Matrix::Random (rows, cols);
}

}  // namespace

TEST (Gemm, ComputesWithTheBackendTheBuildChose)
{
  EXPECT_EQ (std::string (gemmBackend ()).rfind (SYMMATCH_BLAS " ", 0), 0u) << gemmBackend ();
}

TEST (Gemm, MatchesEigensProductForEveryLayout)
{
  // 4100 rows: more than one of gemm's row blocks.
  const Matrix a = randomMatrix (4100, 7, 1), b = randomMatrix (7, 5, 2), c0 = randomMatrix (4100, 5, 3);
  const Matrix expected = 2.0f * a * b + 0.5f * c0;
  const auto close = [&] (const auto& c) { return (Matrix (c) - expected).cwiseAbs ().maxCoeff () < 1e-4f; };

  Matrix c = c0;
  multiply (a, b, c, 2.0f, 0.5f, 2);
  EXPECT_TRUE (close (c));
  const Matrix at = a.transpose (), bt = b.transpose ();
  c = c0;
  multiply (at.transpose (), b, c, 2.0f, 0.5f, 2);
  EXPECT_TRUE (close (c));
  c = c0;
  multiply (a, bt.transpose (), c, 2.0f, 0.5f, 1);
  EXPECT_TRUE (close (c));
  RowMatrix r = c0;  // a row-major target is computed as its transpose
  multiply (at.transpose (), bt.transpose (), r, 2.0f, 0.5f, 2);
  EXPECT_TRUE (close (r));

  // beta = 0 ignores what the target held, NaN included; beta = 1 adds to it.
  Matrix wide = Matrix::Constant (4100, 9, std::numeric_limits<float>::quiet_NaN ());
  multiply (a, b, wide.middleCols (2, 5), 1.0f, 0.0f, 2);
  EXPECT_LT ((Matrix (wide.middleCols (2, 5)) - a * b).cwiseAbs ().maxCoeff (), 1e-4f);
  EXPECT_TRUE (wide.col (0).array ().isNaN ().all ());
  c = c0;
  multiply (a, b, c, 1.0f, 1.0f, 1);
  EXPECT_LT ((c - (a * b + c0)).cwiseAbs ().maxCoeff (), 1e-4f);
}

TEST (Gemm, ConcurrentCallersWithDifferentThreadCountsGetTheirSerialResults)
{
  // Deep enough that Eigen blocks the product differently for 1 and 2 threads, so a caller
  // that ran with the other's count would see different bits.
  const Matrix a = randomMatrix (400, 1500, 4), b = randomMatrix (1500, 300, 5);
  const auto product = [&] (int threads) {
    Matrix c (a.rows (), b.cols ());
    multiply (a, b, c, 1.0f, 0.0f, threads);
    return c;
  };
  const Matrix serial[2] = {product (1), product (2)};
  std::atomic<int> differing[2] = {{0}, {0}};
  std::vector<std::thread> callers;
  for (int t = 0; t < 2; ++t)
    callers.emplace_back ([&, t] {
      for (int i = 0; i < 100; ++i)
        differing[t] += product (t + 1) != serial[t];
    });
  for (std::thread& caller : callers)
    caller.join ();
  EXPECT_EQ (differing[0], 0) << "1 thread";
  EXPECT_EQ (differing[1], 0) << "2 threads";
}

TEST (Gemm, LeavesTheCallersOpenMPThreadCountAsItWas)
{
  const int before = omp_get_max_threads ();
  const Matrix a = randomMatrix (300, 300, 6);
  Matrix c (300, 300);
  multiply (a, a, c, 1.0f, 0.0f, before + 3);
  EXPECT_EQ (omp_get_max_threads (), before);
}
