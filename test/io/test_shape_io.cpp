#include "common/random.h"
#include <pcl/symmatch/shape_io.h>

#include <pcl/PolygonMesh.h>
#include <pcl/common/io.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include "support/exact_cloud.h"
#include "support/temporary_directory.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <string>
#include <vector>

#include <sys/resource.h>
#include <sys/stat.h>

using namespace pcl::symmatch;
using pcl::symmatch::test::exactCloud;
using pcl::symmatch::test::TemporaryDirectory;
namespace fs = std::filesystem;

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using ColorCloud = pcl::PointCloud<pcl::PointXYZRGB>;

void
writeFile (const std::string& path, const std::string& bytes)
{
  // A new file each time: ext4 flushes a file replaced by truncation to disk, which would
  // slow the loops over thousands of inputs a hundredfold.
  std::error_code ignored;
  fs::remove (path, ignored);
  std::ofstream out (path, std::ios::binary | std::ios::trunc);
  out.write (bytes.data (), static_cast<std::streamsize> (bytes.size ()));
  ASSERT_TRUE (out.good ()) << path;
}

std::string
readBytes (const std::string& path)
{
  std::ifstream in (path, std::ios::binary);
  return std::string (std::istreambuf_iterator<char> (in), std::istreambuf_iterator<char> ());
}

std::string
randomBytes (Random& random, std::size_t size)
{
  std::string bytes (size, '\0');
  for (char& byte : bytes)
    byte = static_cast<char> (random.uniformIndex (256));
  return bytes;
}

void
expectSamePoints (const Cloud& expected, const Cloud& actual)
{
  ASSERT_EQ (expected.size (), actual.size ());
  for (std::size_t i = 0; i < expected.size (); ++i) {
    EXPECT_EQ (expected[i].x, actual[i].x) << "point " << i;
    EXPECT_EQ (expected[i].y, actual[i].y) << "point " << i;
    EXPECT_EQ (expected[i].z, actual[i].z) << "point " << i;
  }
}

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

template <typename T>
void
putLittleEndian (std::string& out, T value)
{
  out.append (reinterpret_cast<const char*> (&value), sizeof (T));
}

const std::string kPlyAsciiHeader = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                    "property float z\nend_header\n";
const std::string kPlyBinaryHeader = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\n"
                                     "property float y\nproperty float z\nend_header\n";
const std::string kPcdHeader = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                               "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";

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

#define EXPECT_MENTIONS(text, word) EXPECT_NE (std::string::npos, (text).find (word)) << (text)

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

TEST_F (ShapeIoTest, ObjVerticesInOrderOtherStatementsSkipped)
{
  const std::string text = "# exported\nmtllib shape.mtl\no figure\nv 1 2 3\nv -0.5 0.25 1e2 # comment\n"
                           "vt 0.1 0.2\nvn 0 0 1\nv 4 5 6 0.5 0.5 0.5\n\nv +7 8 9 1.0\ng body\nusemtl skin\n"
                           "f 1/1/1 2/1/1 3/1/1\nf -1 -2 -3\ns off\n";
  Cloud expected;
  expected.push_back (pcl::PointXYZ (1, 2, 3));
  expected.push_back (pcl::PointXYZ (-0.5f, 0.25f, 100));
  expected.push_back (pcl::PointXYZ (4, 5, 6));
  expected.push_back (pcl::PointXYZ (7, 8, 9));
  writeFile (path ("a.obj"), text);
  expectSamePoints (expected, load (path ("a.obj")));

  std::string crlf;
  for (char c : text)
    crlf += c == '\n' ? std::string ("\r\n") : std::string (1, c);
  writeFile (path ("b.obj"), crlf);
  expectSamePoints (expected, load (path ("b.obj")));
}

TEST_F (ShapeIoTest, OffVariantsRoundTrip)
{
  Cloud expected;
  expected.push_back (pcl::PointXYZ (0, 0, 0));
  expected.push_back (pcl::PointXYZ (1, 0, 0));
  expected.push_back (pcl::PointXYZ (0, 1.5f, 0));
  expected.push_back (pcl::PointXYZ (0, 0, -1));
  const std::string faces = "3 0 1 2\n3 0 2 3 255 0 0\n";
  const std::vector<std::pair<std::string, std::string>> files = {
      {"plain.off", "# leading comment\nOFF\n# counts next\n4 2 0\n0 0 0\n1 0 0 # comment\n0 1.5 0\n\n0 0 -1\n" +
                        faces + "# trailing comment\n\n"},
      {"counts_on_header.off", "OFF 4 2 0\n0 0 0\n1 0 0\n0 1.5 0\n0 0 -1\n" + faces},
      {"glued.off", "OFF4 2 0\n0 0 0\n1 0 0\n0 1.5 0\n0 0 -1\n" + faces},
      {"colors.off",
       "COFF\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1.5 0 0 0 255 255\n0 0 -1 9 9 9 9\n" + faces},
      {"normals.off", "NOFF\n4 0 0\n0 0 0 0 0 1\n1 0 0 0 0 1\n0 1.5 0 0 0 1\n0 0 -1 0 0 1"},
      {"crlf.off", "OFF\r\n4 2 0\r\n0 0 0\r\n1 0 0\r\n0 1.5 0\r\n0 0 -1\r\n3 0 1 2\r\n3 0 2 3\r\n"},
  };
  for (const auto& [name, content] : files) {
    SCOPED_TRACE (name);
    writeFile (path (name), content);
    expectSamePoints (expected, load (path (name)));
  }
}

TEST_F (ShapeIoTest, ExtensionIsCaseInsensitive)
{
  const Cloud cloud = exactCloud (5, 5);
  ASSERT_EQ (0, pcl::io::savePCDFileBinary (path ("a.PcD"), cloud));
  ASSERT_EQ (0, pcl::io::savePLYFileBinary (path ("a.PLY"), cloud));
  std::string obj, off = "OFF\n5 0 0\n";
  for (const auto& p : cloud) {
    const std::string line = std::to_string (p.x) + " " + std::to_string (p.y) + " " + std::to_string (p.z) + "\n";
    obj += "v " + line;
    off += line;
  }
  writeFile (path ("a.Obj"), obj);
  writeFile (path ("a.OFF"), off);
  for (const char* name : {"a.PcD", "a.PLY", "a.Obj", "a.OFF"}) {
    SCOPED_TRACE (name);
    expectSamePoints (cloud, load (path (name)));
  }
}

// ---------------------------------------------------------------------------------------
// Rejections common to every format

TEST_F (ShapeIoTest, MissingDirectoryAndEmptyFilesAreRejected)
{
  EXPECT_MENTIONS (rejectionOf (path ("missing.ply")), "No such file");
  ASSERT_TRUE (fs::create_directory (path ("dir.off")));
  EXPECT_MENTIONS (rejectionOf (path ("dir.off")), "not a regular file");
  ASSERT_EQ (0, ::mkfifo (path ("fifo.obj").c_str (), 0600));  // no writer: a blocking open would hang
  EXPECT_MENTIONS (rejectionOf (path ("fifo.obj")), "not a regular file");
  for (const char* name : {"e.pcd", "e.ply", "e.obj", "e.off"})
    EXPECT_MENTIONS (rejection (name, ""), "empty file");
}

TEST_F (ShapeIoTest, UnknownExtensionsAreRejected)
{
  EXPECT_MENTIONS (rejection ("a.xyz", "1 2 3\n"), "unknown extension '.xyz'");
  EXPECT_MENTIONS (rejection ("noextension", "OFF\n1 0 0\n1 2 3\n"), "unknown extension");
  EXPECT_MENTIONS (rejection ("a.ply.gz", "ply\n"), "unknown extension '.gz'");
}

TEST_F (ShapeIoTest, ShapesWithoutPointsAreRejected)
{
  EXPECT_MENTIONS (rejection ("z.off", "OFF\n0 0 0\n"), "no points");
  EXPECT_MENTIONS (rejection ("z.obj", "# nothing\nvn 0 0 1\n"), "no points");
  EXPECT_MENTIONS (rejection ("z.ply", "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                                       "property float z\nend_header\n"),
                   "no points");
  EXPECT_MENTIONS (
      rejection ("z.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 0\nHEIGHT 1\nPOINTS 0\nDATA ascii\n"),
      "no points");
}

// ---------------------------------------------------------------------------------------
// OFF

TEST_F (ShapeIoTest, MalformedOffIsRejected)
{
  const std::string v3 = "0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_MENTIONS (rejection ("a.off", "PLY\n3 0 0\n" + v3), "bad header");
  EXPECT_MENTIONS (rejection ("a.off", "OFFX\n3 0 0\n" + v3), "bad header");
  EXPECT_MENTIONS (rejection ("a.off", "# only a comment\n"), "no OFF line");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n"), "counts");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 0\n" + v3), "bad header");
  EXPECT_MENTIONS (rejection ("a.off", "4OFF\n3 0 0\n0 0 0 0\n1 0 0 0\n0 1 0 0\n"), "not supported");
  EXPECT_MENTIONS (rejection ("a.off", "nOFF\n3\n3 0 0\n" + v3), "not supported");
  EXPECT_MENTIONS (rejection ("a.off", "OFF BINARY\n" + std::string ("\0\0\0\3", 4)), "binary OFF");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n-3 0 0\n" + v3), "negative");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 -1 0\n" + v3), "negative");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 1.5 0\n" + v3), "not a non-negative integer");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n1000000000000000 0 0\n" + v3), "can hold");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 1000000000000 0\n" + v3), "can hold");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n99999999999999999999999 0 0\n" + v3), "too large");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n4 0 0\n" + v3 + "# padding comment\n"),
                   "truncated: the header declares 4 vertices");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 2 0\n" + v3 + "3 0 1 2\n"), "truncated");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 0 0\n0 0 0\n1 zero 0\n0 1 0\n"), "line 4: 'zero' is not a number");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 0 0\n0 0 0\n1 0\n0 1 0\n# padding\n"), "3 coordinates");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 0 0\n0 0 0\n1 0 0 red\n0 1 0\n"), "not a number");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 0 0\n0 0 0\nnan 0 0\n0 1 0\n"), "vertex 1 has a non-finite");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 -inf 0\n"), "vertex 2 has a non-finite");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1e999 0\n"), "not finite");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 1 0\n" + v3 + "3 0 1 3\n"), "out of range");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 1 0\n" + v3 + "4 0 1 2\n"), "lists 3 values");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 1 0\n" + v3 + "3 0 1 -2\n"), "negative");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 0 0\n" + v3 + "0 0 1\n"), "after the declared");
  EXPECT_MENTIONS (rejection ("a.off", "OFF\n3 0 0\n0 0 0\n1 0\x01 0\n0 1 0\n"), "binary data");
}

TEST_F (ShapeIoTest, TinyValuesRoundToZeroInsteadOfFailing)
{
  writeFile (path ("a.off"), "OFF\n1 0 0\n1e-50 -1e-42 2\n");
  const Cloud cloud = load (path ("a.off"));
  ASSERT_EQ (1u, cloud.size ());
  EXPECT_EQ (0.0f, cloud[0].x);
  EXPECT_GT (0.0f, cloud[0].y);  // a subnormal
  EXPECT_EQ (2.0f, cloud[0].z);
}

// ---------------------------------------------------------------------------------------
// OBJ

TEST_F (ShapeIoTest, MalformedObjIsRejected)
{
  EXPECT_MENTIONS (rejection ("a.obj", "v 1 2 3\nv 1 two 3\n"), "line 2: 'two' is not a number");
  EXPECT_MENTIONS (rejection ("a.obj", "v 1 2 3\nv 1 2\n"), "3 coordinates");
  EXPECT_MENTIONS (rejection ("a.obj", "v 1 2 3\nv 1 2 3 x\n"), "not a number");
  EXPECT_MENTIONS (rejection ("a.obj", "v 1 2 3\nv 1 NaN 3\n"), "vertex 1 has a non-finite");
  EXPECT_MENTIONS (rejection ("a.obj", "v 1 2 3\nv 1 2 inf\n"), "non-finite");
  EXPECT_MENTIONS (rejection ("a.obj", "v 1 2 3\n" + std::string ("\0\0\0", 3) + "\n"), "binary data");
}

// ---------------------------------------------------------------------------------------
// PLY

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
// PCD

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

// ---------------------------------------------------------------------------------------
// Hostile input

TEST_F (ShapeIoTest, RandomBytesAreRejected)
{
  Random random (2024);
  for (const char* extension : {".pcd", ".ply", ".obj", ".off"})
    for (int trial = 0; trial < 100; ++trial) {
      const std::string name = std::string ("junk") + extension;
      const std::size_t size = 1 + random.uniformIndex (trial < 50 ? 64 : 4096);
      writeFile (path (name), randomBytes (random, size));
      rejectionOf (path (name));
    }
}

TEST_F (ShapeIoTest, ValidHeadersWithRandomBodiesNeverCrash)
{
  const std::vector<std::pair<std::string, std::string>> headers = {
      {"h.pcd", kPcdHeader + "DATA ascii\n"},
      {"h.pcd", kPcdHeader + "DATA binary\n"},
      {"h.pcd", kPcdHeader + "DATA binary_compressed\n"},
      {"h.ply", kPlyAsciiHeader},
      {"h.ply", kPlyBinaryHeader},
      {"h.ply", "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                "property double z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"},
      {"h.off", "OFF\n3 1 0\n"},
      {"h.obj", "v 1 2 3\n"},
  };
  Random random (77);
  for (const auto& [name, header] : headers)
    for (int trial = 0; trial < 200; ++trial)
      loadAnything (name, header + randomBytes (random, random.uniformIndex (200)));
}

TEST_F (ShapeIoTest, TruncationsAndFlippedBytesNeverCrash)
{
  const Cloud cloud = exactCloud (6, 9);
  pcl::PolygonMesh mesh;
  pcl::toPCLPointCloud2 (cloud, mesh.cloud);
  pcl::Vertices face;
  face.vertices = {0, 1, 2};
  mesh.polygons.assign (2, face);
  ASSERT_EQ (0, pcl::io::savePCDFileASCII (path ("s.pcd"), cloud));
  ASSERT_EQ (0, pcl::io::savePCDFileBinaryCompressed (path ("c.pcd"), cloud));
  ASSERT_EQ (0, pcl::io::savePLYFile (path ("s.ply"), mesh));
  ASSERT_EQ (0, pcl::io::savePLYFileBinary (path ("b.ply"), mesh));
  writeFile (path ("s.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  writeFile (path ("s.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  Random random (5);
  for (const char* name : {"s.pcd", "c.pcd", "s.ply", "b.ply", "s.off", "s.obj"}) {
    SCOPED_TRACE (name);
    const std::string bytes = readBytes (path (name));
    const std::string extension = fs::path (name).extension ().string ();
    for (std::size_t size = 0; size < bytes.size (); ++size)
      loadAnything ("cut" + extension, bytes.substr (0, size));
    for (std::size_t at = 0; at < bytes.size (); ++at) {
      std::string flipped = bytes;
      flipped[at] = static_cast<char> (random.uniformIndex (256));
      loadAnything ("flip" + extension, flipped);
    }
  }
}

// ---------------------------------------------------------------------------------------
// Index maps

TEST_F (ShapeIoTest, IndexMapRoundTrips)
{
  const std::vector<int> map = {3, 0, 2, 2, std::numeric_limits<int>::max (), 1};
  std::string error;
  ASSERT_TRUE (saveIndexMap (path ("m.txt"), map, error)) << error;
  EXPECT_EQ ("3\n0\n2\n2\n2147483647\n1\n", readBytes (path ("m.txt")));
  std::vector<int> loaded;
  ASSERT_TRUE (loadIndexMap (path ("m.txt"), loaded, error)) << error;
  EXPECT_EQ (map, loaded);

  for (const std::string text : {"3\n0\n2", "3\r\n0\r\n2\r\n", " 3\n\t0 \n2\n", "003\n0\n2\n"}) {
    writeFile (path ("t.txt"), text);
    ASSERT_TRUE (loadIndexMap (path ("t.txt"), loaded, error)) << error;
    EXPECT_EQ ((std::vector<int>{3, 0, 2}), loaded);
  }
}

TEST_F (ShapeIoTest, MalformedIndexMapsAreRejected)
{
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "empty file"},
      {"1\n2\n\n", "line 3: empty line"},
      {"1\n\n2\n", "line 2: empty line"},
      {"1\n-2\n", "line 2: index '-2' is negative"},
      {"1\n+2\n", "not a non-negative integer"},
      {"1\n2 3\n", "found 2 values"},
      {"1\n2.5\n", "not a non-negative integer"},
      {"1\n0x10\n", "not a non-negative integer"},
      {"abc\n", "line 1: index 'abc'"},
      {"2147483648\n", "too large"},
      {"99999999999999999999999\n", "too large"},
      {std::string ("1\n\0\n", 4), "not a non-negative integer"},
  };
  for (const auto& [text, reason] : cases) {
    SCOPED_TRACE (reason);
    writeFile (path ("bad.txt"), text);
    std::vector<int> map = {42};
    std::string error;
    EXPECT_FALSE (loadIndexMap (path ("bad.txt"), map, error));
    EXPECT_MENTIONS (error, reason);
    EXPECT_MENTIONS (error, "bad.txt");
    EXPECT_EQ (std::string::npos, error.find ('\n')) << error;
    EXPECT_EQ (std::vector<int>{42}, map);
  }
  std::vector<int> map;
  std::string error;
  EXPECT_FALSE (loadIndexMap (path ("missing.txt"), map, error));
  EXPECT_MENTIONS (error, "No such file");
}

TEST_F (ShapeIoTest, UnloadableIndexMapsAreNotSaved)
{
  std::string error;
  ASSERT_TRUE (saveIndexMap (path ("m.txt"), {1, 2}, error)) << error;
  EXPECT_FALSE (saveIndexMap (path ("m.txt"), {}, error));
  EXPECT_MENTIONS (error, "empty");
  EXPECT_FALSE (saveIndexMap (path ("m.txt"), {1, -1, 2}, error));
  EXPECT_MENTIONS (error, "entry 1 is negative");
  EXPECT_EQ ("1\n2\n", readBytes (path ("m.txt")));
  EXPECT_FALSE (directory_.hasTemporaryFiles ());
}

// ---------------------------------------------------------------------------------------
// Atomic writers

ColorCloud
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

/** \brief Both writers, to run every atomicity test on each. */
const std::vector<std::pair<std::string, std::function<bool (const std::string&, std::string&)>>>&
writers ()
{
  static const ColorCloud cloud = coloredCloud (2000);
  static const std::vector<int> map (2000, 1234);
  static const std::vector<std::pair<std::string, std::function<bool (const std::string&, std::string&)>>> all = {
      {"saveColoredPly",
       [] (const std::string& path, std::string& error) { return saveColoredPly (path, cloud, error); }},
      {"saveIndexMap", [] (const std::string& path, std::string& error) { return saveIndexMap (path, map, error); }},
  };
  return all;
}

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

TEST_F (ShapeIoTest, OverwriteKeepsTheModeAndLeavesNoTemporaryFiles)
{
  for (const auto& [name, write] : writers ()) {
    SCOPED_TRACE (name);
    const std::string file = path (name);
    std::string error;
    ASSERT_TRUE (write (file, error)) << error;
    struct stat status;
    ASSERT_EQ (0, ::stat (file.c_str (), &status));
    EXPECT_EQ (0644u, status.st_mode & 07777u);
    ASSERT_EQ (0, ::chmod (file.c_str (), 0640));
    ASSERT_TRUE (write (file, error)) << error;
    ASSERT_EQ (0, ::stat (file.c_str (), &status));
    EXPECT_EQ (0640u, status.st_mode & 07777u);
    EXPECT_FALSE (directory_.hasTemporaryFiles ());
  }
}

TEST_F (ShapeIoTest, SaveIntoAMissingDirectoryFails)
{
  for (const auto& [name, write] : writers ()) {
    SCOPED_TRACE (name);
    std::string error;
    EXPECT_FALSE (write (path ("missing/out"), error));
    EXPECT_MENTIONS (error, "No such file");
    EXPECT_FALSE (fs::exists (path ("missing")));
  }
}

TEST_F (ShapeIoTest, SaveOverADirectoryFailsAndCleansUp)
{
  for (const auto& [name, write] : writers ()) {
    SCOPED_TRACE (name);
    const std::string file = path (name);
    ASSERT_TRUE (fs::create_directory (file));
    writeFile (file + "/inside", "kept");
    std::string error;
    EXPECT_FALSE (write (file, error));
    EXPECT_MENTIONS (error, "cannot replace");
    EXPECT_EQ ("kept", readBytes (file + "/inside"));
    EXPECT_FALSE (directory_.hasTemporaryFiles ());
  }
}

TEST_F (ShapeIoTest, FailedWriteKeepsThePreviousFile)
{
  for (const auto& [name, write] : writers ()) {
    SCOPED_TRACE (name);
    const std::string file = path (name);
    writeFile (file, "previous content");
    // A file size limit makes the write itself fail, even as root; PCL's PLY writer does
    // not notice, the read-back does.
    rlimit saved;
    ASSERT_EQ (0, ::getrlimit (RLIMIT_FSIZE, &saved));
    rlimit limited = saved;
    limited.rlim_cur = 1024;
    const auto previous_handler = std::signal (SIGXFSZ, SIG_IGN);
    ASSERT_EQ (0, ::setrlimit (RLIMIT_FSIZE, &limited));
    std::string error;
    const bool written = write (file, error);
    ASSERT_EQ (0, ::setrlimit (RLIMIT_FSIZE, &saved));
    std::signal (SIGXFSZ, previous_handler);

    EXPECT_FALSE (written);
    EXPECT_MENTIONS (error, "cannot write");
    EXPECT_EQ (std::string::npos, error.find ('\n')) << error;
    EXPECT_EQ ("previous content", readBytes (file));
    EXPECT_FALSE (directory_.hasTemporaryFiles ());
  }
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Meshes

TEST_F (ShapeIoTest, OffMeshFacesRoundTripAndPolygonsAreFanTriangulated)
{
  const std::string file = path ("mesh.OFF");
  writeFile (file, "OFF\n5 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0 # a comment\n0.5 0.5 1\n"
                   "3 0 1 4\n4 1 2 3 0 255 0 0\n\n3 3 4 2\n");
  Cloud vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::string error;
  ASSERT_TRUE (loadMesh (file, vertices, triangles, error)) << error;
  Cloud expected;
  for (const auto& [x, y, z] :
       std::vector<std::array<float, 3>>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5f, 0.5f, 1}})
    expected.push_back (pcl::PointXYZ (x, y, z));
  expectSamePoints (expected, vertices);
  const std::vector<Eigen::Vector3i> expected_triangles = {{0, 1, 4}, {1, 2, 3}, {1, 3, 0}, {3, 4, 2}};
  EXPECT_EQ (expected_triangles, triangles);
  // loadShape reads the same vertices.
  expectSamePoints (expected, load (file));
}

TEST_F (ShapeIoTest, BadMeshFacesAreRefused)
{
  const std::string v3 = "0 0 0\n1 0 0\n0 1 0\n";
  auto meshRejection = [this] (const std::string& name, const std::string& content) {
    writeFile (path (name), content);
    Cloud vertices;
    vertices.push_back (pcl::PointXYZ (7.0f, 8.0f, 9.0f));
    std::vector<Eigen::Vector3i> triangles = {{1, 2, 3}};
    std::string error;
    EXPECT_FALSE (loadMesh (path (name), vertices, triangles, error)) << content;
    EXPECT_EQ (std::string::npos, error.find ('\n')) << error;
    EXPECT_NE (std::string::npos, error.find (path (name))) << error;
    EXPECT_EQ (1u, vertices.size ());
    EXPECT_EQ (1u, triangles.size ());
    return error;
  };
  EXPECT_MENTIONS (meshRejection ("a.off", "OFF\n3 1 0\n" + v3 + "3 0 1 3\n"), "out of range");
  EXPECT_MENTIONS (meshRejection ("a.off", "OFF\n3 1 0\n" + v3 + "3 0 1 -1\n"), "negative");
  EXPECT_MENTIONS (meshRejection ("a.off", "OFF\n3 1 0\n" + v3 + "2 0 1\n"), "not a polygon");
  EXPECT_MENTIONS (meshRejection ("a.off", "OFF\n3 1 0\n" + v3 + "3 0 1 1\n"), "appears twice");
  EXPECT_MENTIONS (meshRejection ("a.off", "OFF\n3 1 0\n" + v3 + "4 0 1 2\n"), "lists 3 values");
  EXPECT_MENTIONS (meshRejection ("a.off", "OFF\n3 0 0\n" + v3), "no faces");
  EXPECT_MENTIONS (meshRejection ("a.off", "OFF\n3 2 0\n" + v3 + "3 0 1 2\n"), "truncated");
  EXPECT_MENTIONS (meshRejection ("a.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"), "non-finite");
  EXPECT_MENTIONS (meshRejection ("a.ply", kPlyAsciiHeader + "0 0 0\n1 0 0\n"), "expected .off");
  // loadShape still only checks faces: a 2-vertex face is fine there.
  writeFile (path ("edge.off"), "OFF\n3 1 0\n" + v3 + "2 0 1\n");
  EXPECT_EQ (3u, load (path ("edge.off")).size ());
}
