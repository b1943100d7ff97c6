#include <pcl/io/pcd_io.h>

#include "support/exact_cloud.h"
#include "support/shape_files.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <string>

using namespace pcl::symmatch::test;

// ---------------------------------------------------------------------------------------
// Round trips

TEST_F (ShapeIoTest, PcdRoundTripsInEveryEncoding)
{
  const Cloud cloud = exactCloud (50, 1);
  ASSERT_EQ (0, pcl::io::savePCDFileASCII (path ("a.pcd"), cloud));
  ASSERT_EQ (0, pcl::io::savePCDFileBinary (path ("b.pcd"), cloud));
  ASSERT_EQ (0, pcl::io::savePCDFileBinaryCompressed (path ("c.pcd"), cloud));
  for (const char* name : {"a.pcd", "b.pcd", "c.pcd"})
    expectSamePoints (cloud, load (path (name)));
}

TEST_F (ShapeIoTest, PcdWithMoreFieldsAndRowsReadsXyzInRowOrder)
{
  const Cloud xyz = exactCloud (12, 2);
  pcl::PointCloud<pcl::PointXYZRGBNormal> rich;
  for (std::size_t i = 0; i < xyz.size (); ++i) {
    pcl::PointXYZRGBNormal point;
    point.x = xyz[i].x;
    point.y = xyz[i].y;
    point.z = xyz[i].z;
    point.r = static_cast<std::uint8_t> (i);
    point.normal_x = 1.0f;
    point.curvature = std::numeric_limits<float>::quiet_NaN ();  // allowed outside x, y, z
    rich.push_back (point);
  }
  rich.width = 4;
  rich.height = 3;
  ASSERT_EQ (0, pcl::io::savePCDFileASCII (path ("a.pcd"), rich));
  ASSERT_EQ (0, pcl::io::savePCDFileBinary (path ("b.pcd"), rich));
  ASSERT_EQ (0, pcl::io::savePCDFileBinaryCompressed (path ("c.pcd"), rich));
  for (const char* name : {"a.pcd", "b.pcd", "c.pcd"})
    expectSamePoints (xyz, load (path (name)));
}

TEST_F (ShapeIoTest, PcdWithDoubleAndIntegerCoordinates)
{
  std::string bytes = "FIELDS x y z\nSIZE 8 2 1\nTYPE F I U\nPOINTS 2\nDATA binary\n";
  putLittleEndian (bytes, 1.5);
  putLittleEndian (bytes, std::int16_t (-300));
  putLittleEndian (bytes, std::uint8_t (200));
  putLittleEndian (bytes, -0.25);
  putLittleEndian (bytes, std::int16_t (7));
  putLittleEndian (bytes, std::uint8_t (0));
  writeFile (path ("d.pcd"), bytes);
  Cloud expected;
  expected.push_back (pcl::PointXYZ (1.5f, -300.0f, 200.0f));
  expected.push_back (pcl::PointXYZ (-0.25f, 7.0f, 0.0f));
  expectSamePoints (expected, load (path ("d.pcd")));
}

// ---------------------------------------------------------------------------------------
// Rejections

TEST_F (ShapeIoTest, MalformedPcdHeadersAreRejected)
{
  const std::string data = "DATA ascii\n0 0 0\n1 1 1\n";
  EXPECT_MENTIONS (rejection ("a.pcd", kPcdHeader), "no DATA line");
  EXPECT_MENTIONS (rejection ("a.pcd", kPcdHeader + "COLOR red\n" + data), "bad header line");
  EXPECT_MENTIONS (rejection ("a.pcd", kPcdHeader + "POINTS 2\n" + data), "second POINTS");
  EXPECT_MENTIONS (rejection ("a.pcd", kPcdHeader + "DATA text\n0 0 0\n1 1 1\n"), "bad header line");
  EXPECT_MENTIONS (rejection ("a.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nPOINTS 2\n" + data),
                   "differs from POINTS");
  EXPECT_MENTIONS (rejection ("a.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS -2\n" + data), "negative");
  EXPECT_MENTIONS (rejection ("a.pcd", "FIELDS x y z\nSIZE 4 4\nTYPE F F F\nPOINTS 2\n" + data), "one entry per");
  EXPECT_MENTIONS (rejection ("a.pcd", "FIELDS x y z\nSIZE 4 4 2\nTYPE F F F\nPOINTS 2\n" + data), "TYPE 'F'");
  EXPECT_MENTIONS (rejection ("a.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 2 1\nPOINTS 2\n" + data),
                   "COUNT 2");
  EXPECT_MENTIONS (rejection ("a.pcd", "FIELDS x y w\nSIZE 4 4 4\nTYPE F F F\nPOINTS 2\n" + data), "no z field");
  EXPECT_MENTIONS (rejection ("a.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 2\n"), "no DATA line");
  EXPECT_MENTIONS (rejection ("a.pcd", std::string ("FIELDS x y z\n\x7f\x45LF\n", 17)), "binary data");
}

TEST_F (ShapeIoTest, MalformedPcdDataIsRejected)
{
  EXPECT_MENTIONS (rejection ("a.pcd", kPcdHeader + "DATA ascii\n0 0 0\n"), "truncated or corrupted");
  EXPECT_MENTIONS (rejection ("a.pcd", kPcdHeader + "DATA ascii\n0 0 0\n      \n"), "truncated: the header declares 2");
  EXPECT_MENTIONS (rejection ("a.pcd", kPcdHeader + "DATA ascii\n0 0 0\n4 abc 6\n"), "line 13: 'abc' is not a number");
  EXPECT_MENTIONS (rejection ("a.pcd", kPcdHeader + "DATA ascii\n0 0 0\n4 5    \n"), "line 13: 2 values");
  EXPECT_MENTIONS (rejection ("a.pcd", kPcdHeader + "DATA ascii\n0 0 0\n4 5 6\n7 8 9\n"), "more point lines");
  EXPECT_MENTIONS (rejection ("a.pcd", kPcdHeader + "DATA ascii\nnan nan nan\n4 5 6\n"), "vertex 0 has a non-finite");
  EXPECT_MENTIONS (rejection ("a.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 4000000000\nDATA ascii\n0 0 0\n"),
                   "can hold");
  EXPECT_MENTIONS (rejection ("a.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 4000000000\nDATA binary\n0 0 0\n"),
                   "truncated");
  EXPECT_MENTIONS (rejection ("a.pcd", kPcdHeader + "DATA binary\n" + std::string (23, 'a')), "truncated");
  EXPECT_MENTIONS (rejection ("a.pcd", kPcdHeader + "DATA binary\n" + std::string (25, 'a')), "unexpected bytes");

  std::string sizes;
  putLittleEndian (sizes, std::uint32_t (1000));
  putLittleEndian (sizes, std::uint32_t (24));
  EXPECT_MENTIONS (rejection ("a.pcd", kPcdHeader + "DATA binary_compressed\n" + sizes + "abc"), "truncated");
  sizes.clear ();
  putLittleEndian (sizes, std::uint32_t (3));
  putLittleEndian (sizes, std::uint32_t (25));
  EXPECT_MENTIONS (rejection ("a.pcd", kPcdHeader + "DATA binary_compressed\n" + sizes + "abc"), "corrupted");
  sizes.clear ();
  putLittleEndian (sizes, std::uint32_t (3));
  putLittleEndian (sizes, std::uint32_t (24));
  EXPECT_MENTIONS (rejection ("a.pcd", kPcdHeader + "DATA binary_compressed\n" + sizes + "\xff\xff\xff"), "corrupted");
  sizes.clear ();
  putLittleEndian (sizes, std::uint32_t (3));
  putLittleEndian (sizes, std::uint32_t (1200000000));
  EXPECT_MENTIONS (rejection ("a.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nPOINTS 100000000\n"
                                       "DATA binary_compressed\n" +
                                           sizes + "abc"),
                   "cannot unpack");
}

TEST_F (ShapeIoTest, BinaryPcdDataIsNeverReadAsHeader)
{
  // PCL's own reader takes a line after "DATA binary" that looks like a header line as one,
  // and would allocate for these 400 million points.
  std::string data = "POINTS 400000000\n";
  data.resize (24, ' ');
  writeFile (path ("a.pcd"), kPcdHeader + "DATA binary\n" + data);
  EXPECT_EQ (2u, load (path ("a.pcd")).size ());
}
