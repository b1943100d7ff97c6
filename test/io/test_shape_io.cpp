#include "common/random.h"
#include <pcl/symmatch/shape_io.h>

#include <pcl/PolygonMesh.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include "support/exact_cloud.h"
#include "support/shape_files.h"

#include <gtest/gtest.h>

#include <csignal>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <sys/resource.h>
#include <sys/stat.h>

using namespace pcl::symmatch;
using namespace pcl::symmatch::test;
namespace fs = std::filesystem;

namespace {

std::string
randomBytes (Random& random, std::size_t size)
{
  std::string bytes (size, '\0');
  for (char& byte : bytes)
    byte = static_cast<char> (random.uniformIndex (256));
  return bytes;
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

}  // namespace

// ---------------------------------------------------------------------------------------
// Every format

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
// Atomic writers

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
