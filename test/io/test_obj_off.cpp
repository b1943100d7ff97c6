#include <pcl/symmatch/shape_io.h>

#include "support/shape_files.h"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <array>
#include <string>
#include <utility>
#include <vector>

using namespace pcl::symmatch;
using namespace pcl::symmatch::test;

// ---------------------------------------------------------------------------------------
// OBJ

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
// OFF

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
// OFF meshes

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
