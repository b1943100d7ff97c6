#include "common/random.h"
#include <pcl/symmatch/training/training_shape.h>

#include "support/test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

using namespace pcl::symmatch;

namespace {

DatasetShape
sphereShape (int levels)
{
  DatasetShape shape;
  shape.name = "sphere";
  test::icosphere (levels, shape.vertices, shape.triangles);
  shape.rows.resize (shape.vertices.size ());
  std::iota (shape.rows.begin (), shape.rows.end (), 0);
  return shape;
}

float
squaredDistance (const pcl::PointXYZ& a, const pcl::PointXYZ& b)
{
  return (a.getVector3fMap () - b.getVector3fMap ()).squaredNorm ();
}

TEST (TrainingShape, IdentityRowsGiveIdentity)
{
  const DatasetShape shape = sphereShape (2);
  TrainingShape out;
  std::string error;
  ASSERT_TRUE (makeTrainingShape (shape, out, error)) << error;
  EXPECT_EQ (out.name, "sphere");
  ASSERT_EQ (out.vertices.size (), shape.vertices.size ());
  EXPECT_EQ (out.row_of_vertex, shape.rows);
  EXPECT_EQ (out.row_vertex, shape.rows);
  EXPECT_TRUE (out.symmetric_vertex.empty ());
}

TEST (TrainingShape, NeighboursAreTheNearestOtherVerticesInOrder)
{
  DatasetShape shape = sphereShape (2);
  // A coincident copy of vertex 0: it must be listed (at distance 0) and not be confused with
  // the vertex itself.
  shape.vertices.push_back (shape.vertices[0]);
  shape.rows.push_back (int (shape.vertices.size ()) - 1);
  const int n = int (shape.vertices.size ()), k = training_shape_neighbours;
  TrainingShape out;
  std::string error;
  ASSERT_TRUE (makeTrainingShape (shape, out, error)) << error;
  ASSERT_EQ (out.neighbours.size (), std::size_t (n) * std::size_t (k));
  for (int v = 0; v < n; ++v) {
    std::vector<float> others;
    for (int w = 0; w < n; ++w)
      if (w != v)
        others.push_back (squaredDistance (shape.vertices[v], shape.vertices[w]));
    std::sort (others.begin (), others.end ());
    for (int i = 0; i < k; ++i) {
      const int w = out.neighbours[std::size_t (v) * k + i];
      ASSERT_GE (w, 0);
      ASSERT_LT (w, n);
      EXPECT_NE (w, v);
      EXPECT_FLOAT_EQ (squaredDistance (shape.vertices[v], shape.vertices[w]), others[i]) << v << " " << i;
    }
  }
  EXPECT_EQ (out.neighbours[0], n - 1);
  EXPECT_EQ (out.neighbours[std::size_t (n - 1) * k], 0);
}

TEST (TrainingShape, FewerVerticesThanNeighboursPadsTheLists)
{
  DatasetShape shape = sphereShape (0);  // the icosahedron's 12 vertices
  const int n = int (shape.vertices.size ()), k = training_shape_neighbours;
  ASSERT_LT (n, k + 1);
  TrainingShape out;
  std::string error;
  ASSERT_TRUE (makeTrainingShape (shape, out, error)) << error;
  ASSERT_EQ (out.neighbours.size (), std::size_t (n) * std::size_t (k));
  for (int v = 0; v < n; ++v) {
    const int* list = &out.neighbours[std::size_t (v) * k];
    std::vector<int> listed (list, list + n - 1);
    std::sort (listed.begin (), listed.end ());
    std::vector<int> expected;
    for (int w = 0; w < n; ++w)
      if (w != v)
        expected.push_back (w);
    EXPECT_EQ (listed, expected) << v;
    for (int i = n - 1; i < k; ++i)
      EXPECT_EQ (list[i], -1) << v;
  }
}

TEST (TrainingShape, RemeshedRowsGiveEachVertexItsNearestRow)
{
  DatasetShape shape = sphereShape (2);
  const int n = int (shape.vertices.size ());
  Random random (3);
  shape.rows = random.sampleWithoutReplacement (n, 40);
  // Many-to-one rows, as FAUST-R's: a vertex named twice takes the lower row.
  shape.rows.push_back (shape.rows[5]);
  shape.symmetry_rows.resize (shape.rows.size ());
  for (int& row : shape.symmetry_rows)
    row = int (random.uniformIndex (std::uint64_t (n)));
  TrainingShape out;
  std::string error;
  ASSERT_TRUE (makeTrainingShape (shape, out, error)) << error;
  ASSERT_EQ (out.row_of_vertex.size (), std::size_t (n));
  EXPECT_EQ (out.row_vertex, shape.rows);
  ASSERT_EQ (out.symmetric_vertex.size (), std::size_t (n));
  for (int v = 0; v < n; ++v) {
    const int row = out.row_of_vertex[v];
    ASSERT_GE (row, 0);
    ASSERT_LT (row, int (shape.rows.size ()));
    EXPECT_EQ (out.symmetric_vertex[v], shape.symmetry_rows[row]);
    const auto named = std::find (shape.rows.begin (), shape.rows.end (), v);
    if (named != shape.rows.end ()) {
      EXPECT_EQ (row, int (named - shape.rows.begin ())) << "vertex " << v;
      continue;
    }
    float best = std::numeric_limits<float>::max ();
    for (const int r : shape.rows)
      best = std::min (best, squaredDistance (shape.vertices[v], shape.vertices[r]));
    EXPECT_NEAR (squaredDistance (shape.vertices[v], shape.vertices[shape.rows[row]]), best, 1e-6f) << "vertex " << v;
  }
}

TEST (TrainingShape, TiesGoToTheLowestRow)
{
  // The origin is equally near (squared distance exactly 1) to the six axis points: more ties
  // than the first search looks at.
  DatasetShape shape;
  shape.name = "star";
  shape.vertices.push_back (pcl::PointXYZ (0, 0, 0));
  for (int axis = 0; axis < 3; ++axis)
    for (const float sign : {1.0f, -1.0f}) {
      pcl::PointXYZ point (0, 0, 0);
      point.data[axis] = sign;
      shape.vertices.push_back (point);
    }
  for (const std::vector<int>& rows : {std::vector<int>{4, 2, 6, 1, 5, 3}, std::vector<int>{3, 6, 5, 1, 2, 4}}) {
    shape.rows = rows;
    TrainingShape out;
    std::string error;
    ASSERT_TRUE (makeTrainingShape (shape, out, error)) << error;
    EXPECT_EQ (out.row_of_vertex[0], 0);
    for (int r = 0; r < 6; ++r)
      EXPECT_EQ (out.row_of_vertex[rows[r]], r);
  }
}

TEST (TrainingShape, CorrespondingVertexAcrossAShuffledCopy)
{
  const DatasetShape a = sphereShape (2);
  const int n = int (a.vertices.size ());
  Random random (5);
  const std::vector<int> order = random.sampleWithoutReplacement (n, n);  // b's vertex order[i] is a's vertex i
  DatasetShape b = a;
  b.name = "shuffled";
  for (int i = 0; i < n; ++i) {
    b.vertices[order[i]] = a.vertices[i];
    b.rows[i] = order[i];
  }
  TrainingShape ta, tb;
  std::string error;
  ASSERT_TRUE (makeTrainingShape (a, ta, error)) << error;
  ASSERT_TRUE (makeTrainingShape (b, tb, error)) << error;
  for (int v = 0; v < n; ++v) {
    EXPECT_EQ (correspondingVertex (ta, tb, v), order[v]);
    EXPECT_EQ (correspondingVertex (tb, ta, order[v]), v);
  }
}

TEST (TrainingShape, BadInputIsAnError)
{
  const DatasetShape good = sphereShape (1);
  const int n = int (good.vertices.size ());
  std::vector<DatasetShape> bad (7, good);
  bad[0].vertices.clear ();
  bad[1].vertices[3].y = std::numeric_limits<float>::quiet_NaN ();
  bad[2].rows.clear ();
  bad[3].rows[4] = n;
  bad[4].rows[0] = -1;
  bad[5].symmetry_rows.assign (good.rows.size () - 1, 0);
  bad[6].symmetry_rows.assign (good.rows.size (), 0);
  bad[6].symmetry_rows[2] = n + 7;
  for (std::size_t i = 0; i < bad.size (); ++i) {
    TrainingShape out;
    out.name = "untouched";
    std::string error;
    EXPECT_FALSE (makeTrainingShape (bad[i], out, error)) << "case " << i;
    EXPECT_FALSE (error.empty ()) << "case " << i;
    EXPECT_EQ (error.find ('\n'), std::string::npos);
    EXPECT_EQ (out.name, "untouched") << "case " << i;
  }
}

}  // namespace
