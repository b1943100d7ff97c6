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
