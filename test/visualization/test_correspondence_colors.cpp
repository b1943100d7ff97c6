#include <pcl/symmatch/visualization/correspondence_colors.h>

#include "support/exact_cloud.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

using namespace pcl::symmatch;
using pcl::symmatch::test::exactCloud;

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using ColorCloud = pcl::PointCloud<pcl::PointXYZRGB>;

std::vector<int>
identityMap (std::size_t size)
{
  std::vector<int> map (size);
  for (std::size_t i = 0; i < size; ++i)
    map[i] = static_cast<int> (i);
  return map;
}

Eigen::Vector3i
colorOf (const pcl::PointXYZRGB& point)
{
  return Eigen::Vector3i (point.r, point.g, point.b);
}

TEST (ColorByPosition, IsContinuousInRangeAndTellsLeftFromRight)
{
  const Cloud cloud = exactCloud (500, 21);
  std::vector<Eigen::Vector3f> rgb;
  colorByPosition (cloud, rgb);
  ASSERT_EQ (cloud.size (), rgb.size ());
  Eigen::Array3f low = cloud[0].getArray3fMap (), high = low;
  for (const auto& point : cloud) {
    low = low.min (point.getArray3fMap ());
    high = high.max (point.getArray3fMap ());
  }
  const Eigen::Array3f extent = high - low;
  for (std::size_t i = 0; i < cloud.size (); ++i) {
    EXPECT_GE (rgb[i].minCoeff (), 0.2f - 1e-6f);
    EXPECT_LE (rgb[i].maxCoeff (), 1.0f + 1e-6f);
    // Lipschitz: the colour moves at most 0.8 per bounding-box extent, channel by channel.
    for (std::size_t j = 0; j < 20; ++j) {
      const Eigen::Array3f moved = (cloud[i].getArray3fMap () - cloud[j].getArray3fMap ()).abs () / extent;
      EXPECT_TRUE (((rgb[i] - rgb[j]).array ().abs () <= 0.8f * moved + 1e-5f).all ());
    }
  }
  // The leftmost and rightmost points differ in red by the whole range.
  std::size_t left = 0, right = 0;
  for (std::size_t i = 0; i < cloud.size (); ++i) {
    left = cloud[i].x < cloud[left].x ? i : left;
    right = cloud[i].x > cloud[right].x ? i : right;
  }
  EXPECT_NEAR (0.2f, rgb[left][0], 1e-6f);
  EXPECT_NEAR (1.0f, rgb[right][0], 1e-6f);

  Cloud flat;
  flat.push_back (pcl::PointXYZ (0, 1, 5));
  flat.push_back (pcl::PointXYZ (2, 1, 5));
  colorByPosition (flat, rgb);
  ASSERT_EQ (2u, rgb.size ());
  EXPECT_FLOAT_EQ (0.6f, rgb[0][1]);  // an axis of zero extent gives the middle value
  EXPECT_FLOAT_EQ (0.6f, rgb[1][2]);
  colorByPosition (Cloud (), rgb);
  EXPECT_TRUE (rgb.empty ());
}

TEST (SideBySide, IdentityMapGivesTheSameColoursAndShiftsTheSource)
{
  const Cloud cloud = exactCloud (100, 31);
  ColorCloud out;
  sideBySide (cloud, cloud, identityMap (cloud.size ()), out);
  ASSERT_EQ (2 * cloud.size (), out.size ());
  EXPECT_EQ (out.size (), out.width);
  EXPECT_EQ (1u, out.height);
  float low = cloud[0].x, high = low;
  for (const auto& point : cloud) {
    low = std::min (low, point.x);
    high = std::max (high, point.x);
  }
  const float shift = 1.2f * (high - low);
  const std::size_t n = cloud.size ();
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ (cloud[i].x, out[i].x);
    EXPECT_EQ (cloud[i].y, out[i].y);
    EXPECT_EQ (cloud[i].z, out[i].z);
    EXPECT_FLOAT_EQ (cloud[i].x + shift, out[n + i].x);
    EXPECT_EQ (cloud[i].y, out[n + i].y);
    EXPECT_EQ (cloud[i].z, out[n + i].z);
    EXPECT_EQ (colorOf (out[i]), colorOf (out[n + i])) << i;
  }
}

TEST (SideBySide, SourceTakesTheColourOfItsMatchAndTheWiderShapeSetsTheShift)
{
  Cloud target, source;
  for (int i = 0; i < 5; ++i)
    target.push_back (pcl::PointXYZ (static_cast<float> (i), static_cast<float> (i % 2), 0));  // width 4
  for (int i = 0; i < 3; ++i)
    source.push_back (pcl::PointXYZ (static_cast<float> (i) * 5, 0, 1));  // width 10
  ColorCloud out;
  sideBySide (source, target, {4, -1}, out);  // shorter than source: its last point is unmatched
  ASSERT_EQ (8u, out.size ());
  EXPECT_EQ (colorOf (out[4]), colorOf (out[5]));
  EXPECT_EQ (Eigen::Vector3i::Zero (), colorOf (out[6]));
  EXPECT_EQ (Eigen::Vector3i::Zero (), colorOf (out[7]));
  EXPECT_FLOAT_EQ (12.0f, out[5].x);
  EXPECT_FLOAT_EQ (17.0f, out[6].x);
  EXPECT_FLOAT_EQ (22.0f, out[7].x);
  EXPECT_FLOAT_EQ (1.0f, out[5].z);

  sideBySide (source, target, {0, 1, 5}, out);  // 5 is beyond the target
  EXPECT_EQ (Eigen::Vector3i::Zero (), colorOf (out[7]));

  Cloud point;
  point.push_back (pcl::PointXYZ (3, 3, 3));
  sideBySide (point, point, {0}, out);  // flat in x: still apart
  ASSERT_EQ (2u, out.size ());
  EXPECT_FLOAT_EQ (4.2f, out[1].x);
}

/** \brief A cloud symmetric about x = 0.5: point i and point i + n/2 are mirror images. */
Cloud
mirroredCloud (std::size_t half, std::vector<int>& mirror)
{
  const Cloud one_side = exactCloud (half, 41);
  Cloud cloud;
  for (const auto& point : one_side)
    cloud.push_back (pcl::PointXYZ (0.5f + std::abs (point.x) + 0.125f, point.y, point.z));
  for (const auto& point : one_side)
    cloud.push_back (pcl::PointXYZ (0.5f - std::abs (point.x) - 0.125f, point.y, point.z));
  mirror.resize (2 * half);
  for (std::size_t i = 0; i < half; ++i) {
    mirror[i] = static_cast<int> (half + i);
    mirror[half + i] = static_cast<int> (i);
  }
  return cloud;
}

TEST (SymmetryColors, ACorrectMapPaintsMirrorPointsAlike)
{
  std::vector<int> mirror;
  const Cloud cloud = mirroredCloud (60, mirror);
  ColorCloud out;
  symmetryColors (cloud, mirror, out);
  ASSERT_EQ (cloud.size (), out.size ());
  for (std::size_t i = 0; i < cloud.size (); ++i) {
    EXPECT_EQ (cloud[i].x, out[i].x);
    EXPECT_EQ (cloud[i].y, out[i].y);
    EXPECT_EQ (cloud[i].z, out[i].z);
    EXPECT_EQ (colorOf (out[i]), colorOf (out[mirror[i]])) << i;
  }
}

TEST (SymmetryColors, TheIdentityLeavesTheSidesDifferent)
{
  std::vector<int> mirror;
  const Cloud cloud = mirroredCloud (60, mirror);
  ColorCloud out, by_position;
  symmetryColors (cloud, identityMap (cloud.size ()), out);
  sideBySide (cloud, cloud, identityMap (cloud.size ()), by_position);
  ASSERT_EQ (cloud.size (), out.size ());
  for (std::size_t i = 0; i < cloud.size (); ++i) {
    EXPECT_EQ (colorOf (by_position[i]), colorOf (out[i]));  // every point in its own colour
    EXPECT_NE (out[i].r, out[mirror[i]].r);                  // and the two sides differ
  }
  symmetryColors (cloud, {}, out);  // no match: the left side is black, the right keeps its colours
  for (std::size_t i = 0; i < cloud.size (); ++i)
    EXPECT_EQ (cloud[i].x < 0.5f, colorOf (out[i]) == Eigen::Vector3i::Zero ()) << i;
  symmetryColors (Cloud (), {}, out);
  EXPECT_TRUE (out.empty ());
}

}  // namespace
