#include "common/random.h"
#include <pcl/symmatch/data/dataset.h>

#include "support/benchmark_data.h"
#include "support/temporary_directory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

using namespace pcl::symmatch;
using pcl::symmatch::test::TemporaryDirectory;
namespace fs = std::filesystem;

namespace {

/** A temporary folder for tiny datasets written by the tests, removed afterwards. */
class TinyDataset : public ::testing::Test
{
protected:
  void
  SetUp () override
  {
    root_ = directory_.path ();
    ASSERT_FALSE (root_.empty ());
  }

  static void
  write (const fs::path& path, const std::string& text)
  {
    fs::create_directories (path.parent_path ());
    std::ofstream (path) << text;
  }

  /** A fan of triangles around vertex 0 on vertices (i, 2 i, 3 i) + offset, i = 0..n-1. */
  static void
  writeMesh (const fs::path& path, int n, float offset = 0)
  {
    std::string text = "OFF\n" + std::to_string (n) + " " + std::to_string (n - 2) + " 0\n";
    for (int i = 0; i < n; ++i)
      text += std::to_string (i + offset) + " " + std::to_string (2 * i) + " " + std::to_string (3 * i * i) + "\n";
    for (int i = 1; i + 1 < n; ++i)
      text += "3 0 " + std::to_string (i) + " " + std::to_string (i + 1) + "\n";
    write (path, text);
  }

  /** 1-based rows, one a line. */
  static void
  writeRows (const fs::path& path, const std::vector<int>& rows)
  {
    std::string text;
    for (const int row : rows)
      text += std::to_string (row) + "\n";
    write (path, text);
  }

  /** Three remeshed shapes of 4, 5 and 6 vertices with 3 rows each, and symmetry rows. */
  fs::path
  writeRemeshed ()
  {
    const fs::path folder = root_ / "mine";
    for (int s = 0; s < 3; ++s) {
      const std::string name = "shape" + std::to_string (s);
      writeMesh (folder / "off" / (name + ".off"), 4 + s);
      writeRows (folder / "corres" / (name + ".vts"), {1, 2 + s, 4 + s});
      writeRows (folder / "corres" / (name + ".sym.vts"), {4 + s, 2 + s, 1});
    }
    return folder;
  }

  TemporaryDirectory directory_{"test_dataset"};
  fs::path root_;
};

TEST_F (TinyDataset, SameOrderFolderIsSortedSplitAndIdentity)
{
  const fs::path folder = root_ / "poses";
  // Written out of order: the description sorts by name.
  for (int s = 9; s >= 0; --s)
    writeMesh (folder / "off" / ("p" + std::to_string (s) + ".off"), 5, float (s));
  DatasetDescription d;
  std::string error;
  ASSERT_TRUE (describeDatasetFolder (folder.string (), d, error)) << error;
  EXPECT_EQ (d.name, "poses");
  ASSERT_EQ (d.shapes.size (), 10u);
  EXPECT_EQ (d.shapes.front (), "p0");
  EXPECT_EQ (d.shapes.back (), "p9");
  EXPECT_TRUE (d.same_vertex_order);
  EXPECT_FALSE (d.has_symmetry);
  EXPECT_EQ (d.row_count, 5u);
  EXPECT_EQ (d.train, (std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6, 7}));
  EXPECT_EQ (d.test, (std::vector<std::size_t>{8, 9}));
  EXPECT_EQ (testPairs (d), (std::vector<std::pair<std::size_t, std::size_t>>{{8, 9}, {9, 8}}));

  DatasetShape a, b;
  ASSERT_TRUE (loadDatasetShape (d, 3, a, error)) << error;
  ASSERT_TRUE (loadDatasetShape (d, 9, b, error)) << error;
  EXPECT_EQ (a.name, "p3");
  EXPECT_FLOAT_EQ (a.vertices[2].x, 5.f);  // 2 + offset 3
  EXPECT_EQ (a.triangles.size (), 3u);
  EXPECT_EQ (a.rows, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_TRUE (a.symmetry_rows.empty ());
  EXPECT_EQ (groundTruthPairs (a, b), (std::vector<std::pair<int, int>>{{0, 0}, {1, 1}, {2, 2}, {3, 3}, {4, 4}}));
  EXPECT_FALSE (loadDatasetShape (d, 10, a, error));

  // A shape with another vertex count cannot share the vertex order.
  writeMesh (folder / "off" / "p5.off", 6);
  EXPECT_FALSE (loadDatasetShape (d, 5, a, error));
  EXPECT_NE (error.find ("one vertex order"), std::string::npos) << error;
}

TEST_F (TinyDataset, RemeshedRowsAreZeroBasedWithGroundTruth)
{
  const fs::path folder = writeRemeshed ();
  DatasetDescription d;
  std::string error;
  ASSERT_TRUE (describeDatasetFolder (folder.string () + "/", d, error)) << error;
  EXPECT_EQ (d.name, "mine");
  EXPECT_FALSE (d.same_vertex_order);
  EXPECT_TRUE (d.has_symmetry);
  EXPECT_EQ (d.row_count, 3u);
  EXPECT_EQ (d.train.size (), 3u);  // 3 / 5 = 0 test shapes
  EXPECT_TRUE (d.test.empty ());
  EXPECT_TRUE (testPairs (d).empty ());

  DatasetShape a, c;
  ASSERT_TRUE (loadDatasetShape (d, 0, a, error)) << error;
  ASSERT_TRUE (loadDatasetShape (d, 2, c, error)) << error;
  EXPECT_EQ (a.rows, (std::vector<int>{0, 1, 3}));
  EXPECT_EQ (a.symmetry_rows, (std::vector<int>{3, 1, 0}));
  EXPECT_EQ (c.rows, (std::vector<int>{0, 3, 5}));
  EXPECT_EQ (groundTruthPairs (a, c), (std::vector<std::pair<int, int>>{{0, 0}, {1, 3}, {3, 5}}));
  EXPECT_EQ (symmetryPairs (a), (std::vector<std::pair<int, int>>{{0, 3}, {1, 1}, {3, 0}}));
}

TEST_F (TinyDataset, BadRowsAreErrors)
{
  const fs::path folder = writeRemeshed ();
  DatasetDescription d;
  DatasetShape shape;
  std::string error;
  ASSERT_TRUE (describeDatasetFolder (folder.string (), d, error)) << error;

  writeRows (folder / "corres" / "shape1.vts", {1, 2, 6});  // shape1 has 5 vertices
  EXPECT_FALSE (loadDatasetShape (d, 1, shape, error));
  EXPECT_NE (error.find ("names vertex 6"), std::string::npos) << error;
  writeRows (folder / "corres" / "shape1.vts", {0, 2, 3});  // 0 is not 1-based
  EXPECT_FALSE (loadDatasetShape (d, 1, shape, error));
  writeRows (folder / "corres" / "shape1.vts", {1, 2});
  EXPECT_FALSE (loadDatasetShape (d, 1, shape, error));
  EXPECT_NE (error.find ("expected 3"), std::string::npos) << error;
  writeRows (folder / "corres" / "shape1.vts", {1, 2, 3});
  writeRows (folder / "corres" / "shape1.sym.vts", {1, 2, 9});
  EXPECT_FALSE (loadDatasetShape (d, 1, shape, error));
  EXPECT_NE (error.find ("sym.vts"), std::string::npos) << error;

  fs::remove (folder / "corres" / "shape2.sym.vts");
  EXPECT_FALSE (describeDatasetFolder (folder.string (), d, error));
  EXPECT_NE (error.find ("only 2 of 3"), std::string::npos) << error;
  // Without symmetry files the rows are still required.
  fs::remove (folder / "corres" / "shape0.sym.vts");
  fs::remove (folder / "corres" / "shape1.sym.vts");
  fs::remove (folder / "corres" / "shape2.vts");
  EXPECT_FALSE (describeDatasetFolder (folder.string (), d, error));
  EXPECT_NE (error.find ("shape2 has no row file"), std::string::npos) << error;
}

TEST_F (TinyDataset, BenchmarkNamesSplitsAndFrames)
{
  DatasetDescription d;
  std::string error;
  EXPECT_FALSE (describeDataset (root_.string (), "faust_x", d, error));
  EXPECT_NE (error.find ("unknown dataset 'faust_x'"), std::string::npos) << error;
  EXPECT_FALSE (describeDataset (root_.string (), "scape_a", d, error));
  EXPECT_NE (error.find ("does not exist"), std::string::npos) << error;

  // SCAPE's layout: mesh000 ... mesh071 without mesh052.
  for (int s = 0; s < 72; ++s)
    if (s != 52) {
      const std::string number = std::to_string (s);
      writeMesh (root_ / "scape_a" / "off" / ("mesh" + std::string (3 - number.size (), '0') + number + ".off"), 4);
    }
  ASSERT_TRUE (describeDataset (root_.string (), "scape_a", d, error)) << error;
  ASSERT_EQ (d.shapes.size (), 71u);
  EXPECT_EQ (d.train.size (), 59u);
  ASSERT_EQ (d.test.size (), 12u);
  EXPECT_EQ (d.shapes[d.test.front ()], "mesh060");  // 12th from the end, past the gap
  EXPECT_EQ (testPairs (d).size (), 12u * 11u);
  DatasetShape shape;
  ASSERT_TRUE (loadDatasetShape (d, 0, shape, error)) << error;
  // SCAPE vertex (1, 2, 3) is (-z, x, -y) in the library frame.
  EXPECT_FLOAT_EQ (shape.vertices[1].x, -3.f);
  EXPECT_FLOAT_EQ (shape.vertices[1].y, 1.f);
  EXPECT_FLOAT_EQ (shape.vertices[1].z, -2.f);
  EXPECT_NEAR (d.to_library_frame.determinant (), 1.f, 1e-6f);

  for (int s = 0; s < 100; ++s) {
    const std::string number = std::to_string (s);
    writeMesh (root_ / "faust_r" / "off" / ("tr_reg_" + std::string (3 - number.size (), '0') + number + ".off"), 4);
  }
  EXPECT_FALSE (describeDataset (root_.string (), "faust_r", d, error));
  EXPECT_NE (error.find ("has no row file"), std::string::npos) << error;
  fs::rename (root_ / "faust_r", root_ / "faust_a");
  ASSERT_TRUE (describeDataset (root_.string (), "faust_a", d, error)) << error;
  EXPECT_EQ (d.train.size (), 80u);
  EXPECT_EQ (d.test.front (), 80u);
  EXPECT_EQ (d.test.back (), 99u);
  EXPECT_TRUE (d.to_library_frame.isIdentity ());
  fs::remove (root_ / "faust_a" / "off" / "tr_reg_042.off");
  EXPECT_FALSE (describeDataset (root_.string (), "faust_a", d, error));
  EXPECT_NE (error.find ("99 shapes"), std::string::npos) << error;
}

TEST (DatasetNoise, DeterministicWithTheRequestedSigma)
{
  pcl::PointCloud<pcl::PointXYZ> clean;
  for (int i = 0; i < 20000; ++i)
    clean.push_back (pcl::PointXYZ (0, -0.85f + 1.7f * float (i) / 19999.f, 1));
  EXPECT_NEAR (faustNoiseSigma (clean), 0.01, 1e-6);
  EXPECT_EQ (faustNoiseSigma (pcl::PointCloud<pcl::PointXYZ> ()), 0.0);

  pcl::PointCloud<pcl::PointXYZ> a = clean, b = clean, c = clean;
  addGaussianNoise (a, 0.01, noiseSeed (7, 3));
  addGaussianNoise (b, 0.01, 10);
  addGaussianNoise (c, 0.01, noiseSeed (7, 4));
  double sum = 0, squares = 0;
  std::size_t differ = 0;
  for (std::size_t i = 0; i < clean.size (); ++i) {
    EXPECT_EQ (a[i].getVector3fMap (), b[i].getVector3fMap ());
    differ += a[i].x != c[i].x;
    for (int k = 0; k < 3; ++k) {
      const double delta = double (a[i].data[k]) - double (clean[i].data[k]);
      sum += delta;
      squares += delta * delta;
    }
  }
  EXPECT_GT (differ, clean.size () - 10);
  const double n = 3.0 * double (clean.size ());
  EXPECT_NEAR (sum / n, 0.0, 3e-4);                          // 5 standard errors
  EXPECT_NEAR (std::sqrt (squares / n), 0.01, 0.01 * 0.02);  // within 2 %
  // The stream is fixed by the seed, not the machine: the first draw is pinned.
  EXPECT_FLOAT_EQ (a[0].x - clean[0].x, float (0.01 * Random (noiseSeed (7, 3)).normal ()));
}

TEST (RowOfVertex, OwnRowsThenTheNearestRowVertex)
{
  // Five vertices on a line, rows naming 3, 1 and again 3: a row vertex takes its lowest row,
  // another vertex the row of the nearest row vertex, a tie the lower row.
  DatasetShape shape;
  for (float x : {0.0f, 1.0f, 2.0f, 3.0f, 3.4f})
    shape.vertices.push_back (pcl::PointXYZ (x, 0.0f, 0.0f));
  shape.rows = {3, 1, 3};
  EXPECT_EQ (rowOfVertex (shape), (std::vector<int>{1, 1, 0, 0, 0}));
  shape.rows = {1, 3};
  EXPECT_EQ (rowOfVertex (shape), (std::vector<int>{0, 0, 0, 1, 1}));  // vertex 2 is as near to both

  // Nothing to give: no rows, a row naming no vertex, a vertex that is not finite.
  shape.rows.clear ();
  EXPECT_TRUE (rowOfVertex (shape).empty ());
  shape.rows = {5};
  EXPECT_TRUE (rowOfVertex (shape).empty ());
  shape.rows = {0};
  shape.vertices[2].y = std::nanf ("");
  EXPECT_TRUE (rowOfVertex (shape).empty ());
}

#define SKIP_WITHOUT(dataset)                                                                                          \
  const std::string root = benchmarkData (dataset);                                                                    \
  if (root.empty ())                                                                                                   \
    GTEST_SKIP () << "benchmark data not found (set SYMMATCH_DATA to the folder holding " dataset "/)";

/** Extent of the bounding box along each axis. */
Eigen::Vector3f
extents (const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  Eigen::Vector3f low = cloud[0].getVector3fMap (), high = low;
  for (const auto& point : cloud) {
    low = low.cwiseMin (point.getVector3fMap ());
    high = high.cwiseMax (point.getVector3fMap ());
  }
  return high - low;
}

TEST (RealDataset, FaustRemeshed)
{
  SKIP_WITHOUT ("faust_r");
  DatasetDescription d;
  std::string error;
  ASSERT_TRUE (describeDataset (root, "faust_r", d, error)) << error;
  EXPECT_EQ (d.shapes.size (), 100u);
  EXPECT_EQ (d.train.size (), 80u);
  EXPECT_EQ (d.test.size (), 20u);
  EXPECT_EQ (d.test.front (), 80u);
  EXPECT_FALSE (d.same_vertex_order);
  EXPECT_TRUE (d.has_symmetry);
  EXPECT_EQ (d.row_count, 5000u);
  EXPECT_EQ (testPairs (d).size (), 380u);
  for (const std::size_t index : {std::size_t (0), std::size_t (85)}) {
    DatasetShape shape;
    ASSERT_TRUE (loadDatasetShape (d, index, shape, error)) << error;
    EXPECT_EQ (shape.rows.size (), 5000u);
    EXPECT_EQ (shape.symmetry_rows.size (), 5000u);
    const Eigen::Vector3f size = extents (shape.vertices);
    EXPECT_GT (size.y (), size.x ());
    EXPECT_GT (size.y (), size.z ());
    // Symmetric vertices lie on opposite sides in x and at the same height.
    const Eigen::Vector3f centroid = shape.vertices.getMatrixXfMap (3, 4, 0).rowwise ().mean ();
    double xx = 0, xs = 0, yy = 0, ys = 0;
    for (const auto& [vertex, mirror] : symmetryPairs (shape)) {
      const Eigen::Vector3f p = shape.vertices[vertex].getVector3fMap () - centroid;
      const Eigen::Vector3f q = shape.vertices[mirror].getVector3fMap () - centroid;
      xx += p.x () * p.x ();
      xs += p.x () * q.x ();
      yy += p.y () * p.y ();
      ys += p.y () * q.y ();
    }
    EXPECT_LT (xs / xx, -0.8) << shape.name;
    EXPECT_GT (ys / yy, 0.9) << shape.name;
  }
}

TEST (RealDataset, FaustAligned)
{
  SKIP_WITHOUT ("faust_a");
  DatasetDescription d;
  std::string error;
  ASSERT_TRUE (describeDataset (root, "faust_a", d, error)) << error;
  EXPECT_EQ (d.shapes.size (), 100u);
  EXPECT_EQ (d.test.size (), 20u);
  EXPECT_TRUE (d.same_vertex_order);
  EXPECT_EQ (d.row_count, 6890u);
  DatasetShape a, b;
  ASSERT_TRUE (loadDatasetShape (d, 0, a, error)) << error;
  ASSERT_TRUE (loadDatasetShape (d, 99, b, error)) << error;
  EXPECT_EQ (a.vertices.size (), 6890u);
  EXPECT_EQ (groundTruthPairs (a, b).size (), 6890u);
  const Eigen::Vector3f size = extents (a.vertices);
  EXPECT_GT (size.y (), size.x ());
  EXPECT_GT (size.y (), size.z ());
  // In metres a FAUST body is ~1.7 tall, so the rule gives ~0.01.
  EXPECT_NEAR (faustNoiseSigma (a.vertices), 0.01, 0.0015);
}

TEST (RealDataset, ScapeInTheLibraryFrame)
{
  SKIP_WITHOUT ("scape_a");
  DatasetDescription d;
  std::string error;
  ASSERT_TRUE (describeDataset (root, "scape_a", d, error)) << error;
  EXPECT_EQ (d.shapes.size (), 71u);
  EXPECT_EQ (d.test.size (), 12u);
  EXPECT_EQ (d.train.size (), 59u);
  EXPECT_EQ (d.row_count, 12500u);
  DatasetShape shape;
  ASSERT_TRUE (loadDatasetShape (d, 0, shape, error)) << error;  // mesh000 stands, arms out
  EXPECT_EQ (shape.vertices.size (), 12500u);
  const Eigen::Vector3f size = extents (shape.vertices);
  EXPECT_GT (size.y (), size.x ());
  EXPECT_GT (size.x (), size.z ());  // arms and legs apart along x, the body thin in z
  float low = shape.vertices[0].y, high = low;
  for (const auto& point : shape.vertices) {
    low = std::min (low, point.y);
    high = std::max (high, point.y);
  }
  // Feet at the bottom: the lowest 5 % are two feet, apart in x with a gap between them;
  // toes point to +z (the foot reaches further forward than the shins above it).
  std::vector<float> foot_x;
  double foot_z = 0, shin_z = 0;
  int shins = 0;
  for (const auto& point : shape.vertices) {
    const float t = (point.y - low) / (high - low);
    if (t < 0.05f) {
      foot_x.push_back (point.x);
      foot_z += point.z;
    }
    else if (t > 0.10f && t < 0.15f) {
      shin_z += point.z;
      ++shins;
    }
  }
  ASSERT_FALSE (foot_x.empty ());
  double middle = 0;
  for (const float x : foot_x)
    middle += x;
  middle /= double (foot_x.size ());
  int near_middle = 0, left = 0;
  for (const float x : foot_x) {
    near_middle += std::abs (x - middle) < 0.05;
    left += x < middle;
  }
  EXPECT_EQ (near_middle, 0);
  EXPECT_GT (left, int (foot_x.size ()) / 4);
  EXPECT_LT (left, 3 * int (foot_x.size ()) / 4);
  EXPECT_GT (foot_z / double (foot_x.size ()), shin_z / shins);

  ASSERT_TRUE (loadDatasetShape (d, d.test.back (), shape, error)) << error;
  EXPECT_EQ (shape.name, "mesh071");
}

}  // namespace
