#include <pcl/symmatch/evaluation/map_error.h>

#include <gtest/gtest.h>

using namespace pcl::symmatch;

TEST (EuclideanMapError, HandComputedCase)
{
  pcl::PointCloud<pcl::PointXYZ> target;
  target.push_back (pcl::PointXYZ (0, 0, 0));
  target.push_back (pcl::PointXYZ (3, 4, 0));
  target.push_back (pcl::PointXYZ (0, 0, 1));
  double mean = -1;
  std::string error;
  // Point 0 maps right; point 1 lands 5 away; point 2 has no match and does not count.
  ASSERT_TRUE (euclideanMapError (target, {0, 0, -1}, {0, 1, 2}, mean, error)) << error;
  EXPECT_DOUBLE_EQ (mean, 2.5);
  EXPECT_FALSE (euclideanMapError (target, {0, 0}, {0, 1, 2}, mean, error));
  EXPECT_NE (error.find ("entries"), std::string::npos);
  EXPECT_FALSE (euclideanMapError (target, {0, 7, 0}, {0, 1, 2}, mean, error));
  EXPECT_FALSE (euclideanMapError (target, {0, 1, 2}, {0, 1, -3}, mean, error));
  EXPECT_FALSE (euclideanMapError (target, {-1, -1, -1}, {0, 1, 2}, mean, error));
  EXPECT_NE (error.find ("no point"), std::string::npos);
}

TEST (EuclideanMapError, PointsWithoutAPartnerAreNotMeasured)
{
  // A partial target: point 1's partner is missing (-1 in the truth), whatever the map says.
  pcl::PointCloud<pcl::PointXYZ> target;
  target.push_back (pcl::PointXYZ (0, 0, 0));
  target.push_back (pcl::PointXYZ (3, 4, 0));
  double mean = -1;
  std::string error;
  ASSERT_TRUE (euclideanMapError (target, {1, 0, -1}, {0, -1, 1}, mean, error)) << error;
  EXPECT_DOUBLE_EQ (mean, 5.0);
  EXPECT_FALSE (euclideanMapError (target, {0, 1}, {-1, -1}, mean, error));
  EXPECT_EQ (error, "the ground truth gives no point a match");
  EXPECT_FALSE (euclideanMapError (target, {-1, 1}, {0, -1}, mean, error));
  EXPECT_EQ (error, "the map matches no point that has a true match");
}

TEST (MatchAnswers, CountsTheMatchesKeptAgainstThePartnersThere)
{
  // Truth: points 0-2 have partners, 3-4 none. The map keeps 0, 1 and 3, drops 2 and 4.
  const MatchAnswers answers = countMatchAnswers ({5, 6, -1, 7, -1}, {5, 0, 1, -1, -1});
  EXPECT_EQ (answers.matched_with_partner, 2u);
  EXPECT_EQ (answers.unmatched_with_partner, 1u);
  EXPECT_EQ (answers.matched_without_partner, 1u);
  EXPECT_EQ (answers.unmatched_without_partner, 1u);
  EXPECT_DOUBLE_EQ (answers.precision (), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ (answers.recall (), 2.0 / 3.0);
  EXPECT_DOUBLE_EQ (countMatchAnswers ({-1}, {-1}).precision (), 1.0);
  EXPECT_DOUBLE_EQ (countMatchAnswers ({-1}, {-1}).recall (), 1.0);
}
