#include <pcl/symmatch/shape_io.h>

#include <pcl/PolygonMesh.h>
#include <pcl/common/io.h>
#include <pcl/conversions.h>
#include <pcl/io/ply_io.h>

#include "support/exact_cloud.h"
#include "support/shape_files.h"

#include <gtest/gtest.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>

using namespace pcl::symmatch;
using namespace pcl::symmatch::test;

namespace {

/** \brief Appends a value's bytes, most significant first. */
template <typename T>
void
putBigEndian (std::string& out, T value)
{
  unsigned char bytes[sizeof (T)];
  std::memcpy (bytes, &value, sizeof (T));
  for (std::size_t i = sizeof (T); i-- > 0;)
    out.push_back (static_cast<char> (bytes[i]));
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Round trips

TEST_F (ShapeIoTest, PlyMeshWithFacesRoundTripsInAsciiAndBinary)
{
  const Cloud cloud = exactCloud (30, 3);
  pcl::PolygonMesh mesh;
  pcl::toPCLPointCloud2 (cloud, mesh.cloud);
  for (int i = 0; i + 2 < static_cast<int> (cloud.size ()); ++i) {
    pcl::Vertices face;
    face.vertices = {i, i + 1, i + 2};
    mesh.polygons.push_back (face);
  }
  ASSERT_EQ (0, pcl::io::savePLYFile (path ("a.ply"), mesh));
  ASSERT_EQ (0, pcl::io::savePLYFileBinary (path ("b.ply"), mesh));
  ASSERT_NE (std::string::npos, readBytes (path ("a.ply")).find ("element face 28"));
  ASSERT_NE (std::string::npos, readBytes (path ("b.ply")).find ("element face 28"));
  expectSamePoints (cloud, load (path ("a.ply")));
  expectSamePoints (cloud, load (path ("b.ply")));
}

TEST_F (ShapeIoTest, PlyCloudsWrittenByPclRoundTrip)
{
  const Cloud cloud = exactCloud (20, 4);
  ASSERT_EQ (0, pcl::io::savePLYFileASCII (path ("a.ply"), cloud));
  ASSERT_EQ (0, pcl::io::savePLYFileBinary (path ("b.ply"), cloud));  // with PCL's camera element
  expectSamePoints (cloud, load (path ("a.ply")));
  expectSamePoints (cloud, load (path ("b.ply")));
}

TEST_F (ShapeIoTest, PlyBigEndianMixedTypesAfterAnotherElement)
{
  std::string bytes = "ply\nformat binary_big_endian 1.0\ncomment written by hand\nelement info 2\n"
                      "property list uchar int ids\nelement vertex 3\nproperty double x\nproperty uchar red\n"
                      "property float y\nproperty int z\nelement face 1\nproperty list uchar uint vertex_indices\n"
                      "end_header\n";
  putBigEndian (bytes, std::uint8_t (2));
  putBigEndian (bytes, std::int32_t (7));
  putBigEndian (bytes, std::int32_t (8));
  putBigEndian (bytes, std::uint8_t (0));
  const double xs[3] = {1.5, 0.0, -1000.0};
  const float ys[3] = {-2.25f, 0.5f, 8.0f};
  const std::int32_t zs[3] = {-7, 3, 1 << 20};
  for (int i = 0; i < 3; ++i) {
    putBigEndian (bytes, xs[i]);
    putBigEndian (bytes, std::uint8_t (255));
    putBigEndian (bytes, ys[i]);
    putBigEndian (bytes, zs[i]);
  }
  putBigEndian (bytes, std::uint8_t (3));
  for (std::uint32_t index : {0u, 1u, 2u})
    putBigEndian (bytes, index);
  writeFile (path ("big.ply"), bytes);
  Cloud expected;
  for (int i = 0; i < 3; ++i)
    expected.push_back (pcl::PointXYZ (static_cast<float> (xs[i]), ys[i], static_cast<float> (zs[i])));
  expectSamePoints (expected, load (path ("big.ply")));
}

// ---------------------------------------------------------------------------------------
// Rejections

TEST_F (ShapeIoTest, MalformedPlyHeadersAreRejected)
{
  const std::string body = "0 0 0\n1 1 1\n";
  EXPECT_MENTIONS (rejection ("a.ply", "PLY\n" + kPlyAsciiHeader.substr (4) + body), "not a PLY file");
  EXPECT_MENTIONS (rejection ("a.ply", "ply\nformat ascii 2.0\nelement vertex 2\nproperty float x\n"
                                       "property float y\nproperty float z\nend_header\n" +
                                           body),
                   "bad header");
  EXPECT_MENTIONS (rejection ("a.ply", "ply\nelement vertex 2\nproperty float x\nproperty float y\n"
                                       "property float z\nend_header\n" +
                                           body),
                   "no format line");
  EXPECT_MENTIONS (rejection ("a.ply", kPlyAsciiHeader.substr (0, kPlyAsciiHeader.size () - 11) + body), "bad header");
  EXPECT_MENTIONS (rejection ("a.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                       "property float y\nproperty quaternion z\nend_header\n" +
                                           body),
                   "unknown property type");
  EXPECT_MENTIONS (rejection ("a.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                       "property float y\nend_header\n" +
                                           body),
                   "no z property");
  EXPECT_MENTIONS (rejection ("a.ply", "ply\nformat ascii 1.0\nelement point 2\nproperty float x\n"
                                       "property float y\nproperty float z\nend_header\n" +
                                           body),
                   "no vertex element");
  EXPECT_MENTIONS (rejection ("a.ply", "ply\nformat ascii 1.0\nelement vertex -2\nproperty float x\n"
                                       "property float y\nproperty float z\nend_header\n" +
                                           body),
                   "negative");
  EXPECT_MENTIONS (rejection ("a.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                       "property float y\nproperty float z\nelement blank 5\nend_header\n" +
                                           body),
                   "no properties");
  EXPECT_MENTIONS (rejection ("a.ply", "ply\n" + std::string ("\x01\x02\x03\n", 4)), "binary data");
}

TEST_F (ShapeIoTest, PlyCountsBeyondTheFileAreRejectedBeforeAllocating)
{
  for (const std::string format : {"ascii", "binary_little_endian"}) {
    SCOPED_TRACE (format);
    const std::string header = "ply\nformat " + format +
                               " 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\n"
                               "property float z\nend_header\n";
    EXPECT_MENTIONS (rejection ("a.ply", header + "0 0 0\n"), "can hold");
    const std::string faces = "ply\nformat " + format +
                              " 1.0\nelement vertex 1\nproperty float x\nproperty float y\nproperty float z\n"
                              "element face 99999999999\nproperty list uchar int vertex_indices\nend_header\n";
    EXPECT_MENTIONS (rejection ("a.ply", faces + "0 0 0\n"), "can hold");
  }
}

TEST_F (ShapeIoTest, MalformedAsciiPlyDataIsRejected)
{
  EXPECT_MENTIONS (rejection ("a.ply", kPlyAsciiHeader + "0 0 0\n"), "truncated or corrupted");
  EXPECT_MENTIONS (rejection ("a.ply", kPlyAsciiHeader + "0 0 0\n          \n"), "truncated: the header declares 2");
  EXPECT_MENTIONS (rejection ("a.ply", kPlyAsciiHeader + "0 0 0\n1 abc 1\n"), "line 9: 'abc' is not a number");
  EXPECT_MENTIONS (rejection ("a.ply", kPlyAsciiHeader + "0 0 0\n1 1    \n"), "fewer values");
  EXPECT_MENTIONS (rejection ("a.ply", kPlyAsciiHeader + "0 0 0\n1 1 1 1\n"), "more values");
  EXPECT_MENTIONS (rejection ("a.ply", kPlyAsciiHeader + "0 0 0\n1 1 1\n2 2 2\n"), "after the last element");
  EXPECT_MENTIONS (rejection ("a.ply", kPlyAsciiHeader + "0 0 0\n1 nan 1\n"), "vertex 1 has a non-finite");
  const std::string mesh = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                           "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                           "0 0 0\n1 0 0\n0 1 0\n";
  writeFile (path ("ok.ply"), mesh + "3 0 1 2\n");
  EXPECT_EQ (3u, load (path ("ok.ply")).size ());
  EXPECT_MENTIONS (rejection ("a.ply", mesh + "3 0 1\n"), "fewer values");
  EXPECT_MENTIONS (rejection ("a.ply", mesh + "-3 0 1 2\n"), "negative");
  EXPECT_MENTIONS (rejection ("a.ply", mesh + "3 0 1 2 5\n"), "more values");
  EXPECT_MENTIONS (rejection ("a.ply", mesh), "truncated or corrupted");
  EXPECT_MENTIONS (rejection ("a.ply", mesh + "   \n"), "truncated: the header declares 1 'face'");
}

TEST_F (ShapeIoTest, MalformedBinaryPlyDataIsRejected)
{
  std::string two;
  for (float value : {0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f})
    putLittleEndian (two, value);
  writeFile (path ("ok.ply"), kPlyBinaryHeader + two);
  EXPECT_EQ (2u, load (path ("ok.ply")).size ());
  EXPECT_MENTIONS (rejection ("a.ply", kPlyBinaryHeader + two.substr (0, 20)), "truncated or corrupted");
  EXPECT_MENTIONS (rejection ("a.ply", kPlyBinaryHeader + two + "x"), "1 unexpected bytes");
  std::string infinite = two;
  const float inf = std::numeric_limits<float>::infinity ();
  std::memcpy (&infinite[16], &inf, 4);
  EXPECT_MENTIONS (rejection ("a.ply", kPlyBinaryHeader + infinite), "vertex 1 has a non-finite");

  const std::string mesh = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 1\n"
                           "property list int int vertex_indices\nend_header\n";
  std::string huge_list = two;
  putLittleEndian (huge_list, std::int32_t (2000000000));
  huge_list += "abcdefgh";
  EXPECT_MENTIONS (rejection ("a.ply", mesh + huge_list), "truncated");
  std::string negative_list = two;
  putLittleEndian (negative_list, std::int32_t (-1));
  EXPECT_MENTIONS (rejection ("a.ply", mesh + negative_list), "negative list length");

  std::string doubles = "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty double x\n"
                        "property double y\nproperty double z\nend_header\n";
  for (double value : {1.0, 1e300, 2.0})
    putLittleEndian (doubles, value);
  EXPECT_MENTIONS (rejection ("a.ply", doubles), "non-finite");
}

// ---------------------------------------------------------------------------------------
// Coloured PLY

TEST_F (ShapeIoTest, ColoredPlyRoundTrips)
{
  const ColorCloud cloud = coloredCloud (100);
  std::string error;
  ASSERT_TRUE (saveColoredPly (path ("c.ply"), cloud, error)) << error;
  Cloud xyz;
  pcl::copyPointCloud (cloud, xyz);
  expectSamePoints (xyz, load (path ("c.ply")));
  ColorCloud colors;
  ASSERT_EQ (0, pcl::io::loadPLYFile (path ("c.ply"), colors));
  ASSERT_EQ (cloud.size (), colors.size ());
  for (std::size_t i = 0; i < cloud.size (); ++i) {
    EXPECT_EQ (cloud[i].r, colors[i].r);
    EXPECT_EQ (cloud[i].g, colors[i].g);
    EXPECT_EQ (cloud[i].b, colors[i].b);
  }
  EXPECT_NE (std::string::npos, readBytes (path ("c.ply")).find ("format binary_little_endian"));
  EXPECT_FALSE (directory_.hasTemporaryFiles ());
}

TEST_F (ShapeIoTest, UnloadableColoredCloudsAreNotSaved)
{
  std::string error;
  ColorCloud cloud = coloredCloud (3);
  ASSERT_TRUE (saveColoredPly (path ("c.ply"), cloud, error)) << error;
  const std::string before = readBytes (path ("c.ply"));
  EXPECT_FALSE (saveColoredPly (path ("c.ply"), ColorCloud (), error));
  EXPECT_MENTIONS (error, "empty");
  cloud[1].y = std::numeric_limits<float>::quiet_NaN ();
  EXPECT_FALSE (saveColoredPly (path ("c.ply"), cloud, error));
  EXPECT_MENTIONS (error, "point 1 is not finite");
  EXPECT_EQ (before, readBytes (path ("c.ply")));
  EXPECT_FALSE (directory_.hasTemporaryFiles ());
}
