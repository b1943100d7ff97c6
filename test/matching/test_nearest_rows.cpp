#include "common/random.h"
#include <pcl/symmatch/matching/nearest_rows.h>

#include <gtest/gtest.h>

using namespace pcl::symmatch;

namespace {

Eigen::MatrixXf
randomRows (Eigen::Index rows, Eigen::Index cols, Random& random)
{
  Eigen::MatrixXf x (rows, cols);
  for (Eigen::Index i = 0; i < rows; ++i)
    for (Eigen::Index j = 0; j < cols; ++j)
      x (i, j) = static_cast<float> (random.normal ());
  return x;
}

std::vector<int>
bruteForce (const Eigen::MatrixXf& queries, const Eigen::MatrixXf& points)
{
  std::vector<int> nearest (queries.rows ());
  for (Eigen::Index i = 0; i < queries.rows (); ++i) {
    double best = std::numeric_limits<double>::infinity ();
    for (Eigen::Index j = 0; j < points.rows (); ++j) {
      const double d = (queries.row (i) - points.row (j)).cast<double> ().squaredNorm ();
      if (d < best) {
        best = d;
        nearest[i] = static_cast<int> (j);
      }
    }
  }
  return nearest;
}

}  // namespace

TEST (NearestRows, AgreesWithBruteForceAcrossBlockBoundaries)
{
  Random random (5);
  // More rows than one query block and one point block, in several dimensions.
  for (Eigen::Index dimension : {1, 3, 20, 352}) {
    const Eigen::MatrixXf points = randomRows (4096 + 37, dimension, random);
    const Eigen::MatrixXf queries = randomRows (1100, dimension, random);
    std::vector<int> nearest;
    nearestRows (queries, points, nearest, 2);
    const std::vector<int> expected = bruteForce (queries, points);
    // Where the answers differ, only float rounding may separate them: the distances agree.
    for (std::size_t i = 0; i < expected.size (); ++i) {
      const float mine = (queries.row (i) - points.row (nearest[i])).squaredNorm ();
      const float theirs = (queries.row (i) - points.row (expected[i])).squaredNorm ();
      EXPECT_NEAR (mine, theirs, 1e-4f * (1.0f + theirs)) << "dimension " << dimension << ", query " << i;
    }
    EXPECT_EQ (nearest.size (), expected.size ());
  }
}

TEST (NearestRows, FindsEachPointItselfAndBreaksTiesToTheLowestIndex)
{
  Random random (9);
  Eigen::MatrixXf points = randomRows (300, 20, random);
  points.row (200) = points.row (100);  // a duplicate: the first copy wins
  std::vector<int> nearest;
  nearestRows (points, points, nearest);
  for (int i = 0; i < 300; ++i)
    EXPECT_EQ (nearest[i], i == 200 ? 100 : i);
}

TEST (NearestRows, ThreadCountDoesNotChangeTheResult)
{
  Random random (11);
  const Eigen::MatrixXf points = randomRows (5000, 20, random);
  const Eigen::MatrixXf queries = randomRows (3000, 20, random);
  std::vector<int> serial, parallel;
  nearestRows (queries, points, serial, 1);
  nearestRows (queries, points, parallel, 0);
  EXPECT_EQ (serial, parallel);
}

TEST (NearestRows, NoQueriesGiveAnEmptyResult)
{
  Random random (3);
  std::vector<int> nearest{1, 2, 3};
  nearestRows (Eigen::MatrixXf (0, 4), randomRows (10, 4, random), nearest);
  EXPECT_TRUE (nearest.empty ());
}
