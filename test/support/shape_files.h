#pragma once
// Shape files written byte by byte and read back, for the tests of the shape readers and writers.

#include <pcl/symmatch/shape_io.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "support/exact_cloud.h"
#include "support/temporary_directory.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

namespace pcl {
namespace symmatch {
namespace test {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using ColorCloud = pcl::PointCloud<pcl::PointXYZRGB>;

inline void
writeFile (const std::string& path, const std::string& bytes)
{
  // A new file each time: ext4 flushes a file replaced by truncation to disk, which would
  // slow the loops over thousands of inputs a hundredfold.
  std::error_code ignored;
  std::filesystem::remove (path, ignored);
  std::ofstream out (path, std::ios::binary | std::ios::trunc);
  out.write (bytes.data (), static_cast<std::streamsize> (bytes.size ()));
  ASSERT_TRUE (out.good ()) << path;
}

inline std::string
readBytes (const std::string& path)
{
  std::ifstream in (path, std::ios::binary);
  return std::string (std::istreambuf_iterator<char> (in), std::istreambuf_iterator<char> ());
}

inline void
expectSamePoints (const Cloud& expected, const Cloud& actual)
{
  ASSERT_EQ (expected.size (), actual.size ());
  for (std::size_t i = 0; i < expected.size (); ++i) {
    EXPECT_EQ (expected[i].x, actual[i].x) << "point " << i;
    EXPECT_EQ (expected[i].y, actual[i].y) << "point " << i;
    EXPECT_EQ (expected[i].z, actual[i].z) << "point " << i;
  }
}

template <typename T>
void
putLittleEndian (std::string& out, T value)
{
  out.append (reinterpret_cast<const char*> (&value), sizeof (T));
}

inline const std::string kPlyAsciiHeader = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                           "property float y\nproperty float z\nend_header\n";
inline const std::string kPlyBinaryHeader = "ply\nformat binary_little_endian 1.0\nelement vertex 2\n"
                                            "property float x\nproperty float y\nproperty float z\nend_header\n";
inline const std::string kPcdHeader = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n"
                                      "COUNT 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";

/** \brief exactCloud's points, each with its own colour. */
inline ColorCloud
coloredCloud (std::size_t size)
{
  ColorCloud cloud;
  const Cloud xyz = exactCloud (size, 11);
  for (std::size_t i = 0; i < size; ++i) {
    pcl::PointXYZRGB point;
    point.x = xyz[i].x;
    point.y = xyz[i].y;
    point.z = xyz[i].z;
    point.r = static_cast<std::uint8_t> (i);
    point.g = static_cast<std::uint8_t> (3 * i);
    point.b = static_cast<std::uint8_t> (255 - i);
    cloud.push_back (point);
  }
  return cloud;
}

class ShapeIoTest : public ::testing::Test
{
protected:
  void
  SetUp () override
  {
    dir_ = directory_.path ();
    ASSERT_FALSE (dir_.empty ());
  }

  std::string
  path (const std::string& name) const
  {
    return dir_ + "/" + name;
  }

  /** \brief loadShape must succeed. */
  Cloud
  load (const std::string& file)
  {
    Cloud cloud;
    std::string error;
    EXPECT_TRUE (loadShape (file, cloud, error)) << error;
    EXPECT_EQ (cloud.size (), cloud.width);
    EXPECT_EQ (1u, cloud.height);
    return cloud;
  }

  /** \brief loadShape of file must fail with a one-line reason naming the file, leaving the
   * cloud as it was; returns the reason.
   */
  std::string
  rejectionOf (const std::string& file)
  {
    Cloud cloud;
    cloud.push_back (pcl::PointXYZ (7.0f, 8.0f, 9.0f));
    std::string error;
    EXPECT_FALSE (loadShape (file, cloud, error)) << file;
    EXPECT_FALSE (error.empty ());
    EXPECT_EQ (std::string::npos, error.find ('\n')) << error;
    EXPECT_NE (std::string::npos, error.find (file)) << error;
    EXPECT_EQ (1u, cloud.size ());
    EXPECT_EQ (7.0f, cloud[0].x);
    return error;
  }

  /** \brief Writes content to name in the test directory, then rejectionOf. */
  std::string
  rejection (const std::string& name, const std::string& content)
  {
    writeFile (path (name), content);
    return rejectionOf (path (name));
  }

  /** \brief loadShape on any bytes: it must not crash, and a failure is one line. */
  void
  loadAnything (const std::string& name, const std::string& content)
  {
    writeFile (path (name), content);
    Cloud cloud;
    std::string error;
    if (!loadShape (path (name), cloud, error)) {
      EXPECT_FALSE (error.empty ());
      EXPECT_EQ (std::string::npos, error.find ('\n')) << error;
    }
  }

  TemporaryDirectory directory_{"test_shape_io"};
  std::string dir_;
};

}  // namespace test
}  // namespace symmatch
}  // namespace pcl

#define EXPECT_MENTIONS(text, word) EXPECT_NE (std::string::npos, (text).find (word)) << (text)
