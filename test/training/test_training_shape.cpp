#include "common/random.h"
#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/training/training_shape.h>

#include "support/test_meshes.h"

#include <Eigen/Geometry>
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

namespace {

/** A synthetic figure in pose as a prepared training shape, its vertices turned by turn. */
TrainingShape
figureTrainingShape (const SyntheticFigure& figure, const FigurePose& pose, const Eigen::Matrix3f& turn)
{
  DatasetShape shape;
  shape.name = "figure";
  const Eigen::MatrixXf points = figure.computePoints (pose);
  for (Eigen::Index i = 0; i < points.rows (); ++i) {
    const Eigen::Vector3f p = turn * points.row (i).transpose ();
    shape.vertices.push_back (pcl::PointXYZ (p.x (), p.y (), p.z ()));
  }
  shape.rows.resize (shape.vertices.size ());
  std::iota (shape.rows.begin (), shape.rows.end (), 0);
  TrainingShape out;
  std::string error;
  EXPECT_TRUE (makeTrainingShape (shape, out, error)) << error;
  return out;
}

}  // namespace

TEST (TrainingShape, MirrorNearestSymmetryOfASymmetricShapeIsItsSymmetry)
{
  const SyntheticFigure figure (FigureProportions (), 2000, 3);
  const TrainingShape upright = figureTrainingShape (figure, FigurePose (), Eigen::Matrix3f::Identity ());
  EXPECT_EQ (mirrorNearestSymmetry (upright, Eigen::Matrix3d::Identity ()), figure.getSymmetry ());
  // Turned away, the figure is mirrored in the frame the rotation turns it back to.
  const Eigen::Matrix3d back (Eigen::AngleAxisd (0.7, Eigen::Vector3d (1, 2, 3).normalized ()));
  const TrainingShape turned = figureTrainingShape (figure, FigurePose (), back.transpose ().cast<float> ());
  EXPECT_EQ (mirrorNearestSymmetry (turned, back), figure.getSymmetry ());
  EXPECT_NE (mirrorNearestSymmetry (turned, Eigen::Matrix3d::Identity ()), figure.getSymmetry ());
}

/** The fraction of the vertices of a figure's shape with a symmetric vertex, and the fraction
 * of those whose partner is right: near the true one on the rest pose, where both are on the
 * same part (within three times the mean distance between nearest vertices there).
 */
std::pair<double, double>
keptAndRight (const SyntheticFigure& figure, const std::vector<int>& symmetric)
{
  const std::vector<int> truth = figure.getSymmetry ();
  const Eigen::MatrixXf rest = figure.computePoints (FigurePose ());
  double spacing = 0;
  for (Eigen::Index v = 0; v < rest.rows (); ++v) {
    float nearest = std::numeric_limits<float>::max ();
    for (Eigen::Index u = 0; u < rest.rows (); ++u)
      if (u != v)
        nearest = std::min (nearest, (rest.row (u) - rest.row (v)).squaredNorm ());
    spacing += std::sqrt (double (nearest));
  }
  spacing /= double (rest.rows ());
  int kept = 0, right = 0;
  for (std::size_t v = 0; v < symmetric.size (); ++v)
    if (symmetric[v] >= 0) {
      ++kept;
      right += (rest.row (symmetric[v]) - rest.row (truth[v])).norm () <= 3 * spacing;
    }
  return {double (kept) / double (symmetric.size ()), kept == 0 ? 0.0 : double (right) / double (kept)};
}

TEST (TrainingShape, MirrorNearestSymmetryLeavesOutWhatHasNoMirrorPartner)
{
  const SyntheticFigure figure (FigureProportions (), 2000, 3);
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const TrainingShape shape =
        figureTrainingShape (figure, FigurePose::randomPose (seed), Eigen::Matrix3f::Identity ());
    const std::vector<int> symmetric = mirrorNearestSymmetry (shape, Eigen::Matrix3d::Identity ());
    ASSERT_EQ (symmetric.size (), shape.vertices.size ());
    for (std::size_t v = 0; v < symmetric.size (); ++v)
      if (symmetric[v] >= 0)
        EXPECT_EQ (symmetric[std::size_t (symmetric[v])], int (v)) << "seed " << seed << ", vertex " << v;
    // The limbs a random pose moves lose their partners.
    EXPECT_LT (keptAndRight (figure, symmetric).first, 0.9) << "seed " << seed;
  }
}

TEST (TrainingShape, TheVoteOfAllPosesMendsTheMirrorNearestSymmetryOfEach)
{
  const SyntheticFigure figure (FigureProportions (), 2000, 3);
  std::vector<TrainingShape> shapes;
  // Poses near the rest pose, as most of a collection's are, and poses far from it.
  for (std::uint64_t seed = 1; seed <= 8; ++seed)
    shapes.push_back (figureTrainingShape (figure, FigurePose::randomPose (seed, seed <= 5 ? 0.1f : 0.6f),
                                           Eigen::Matrix3f::Identity ()));
  std::vector<std::pair<double, double>> own;
  for (const TrainingShape& shape : shapes)
    own.push_back (keptAndRight (figure, mirrorNearestSymmetry (shape, Eigen::Matrix3d::Identity ())));
  // Shapes made by hand, without neighbour lists, get the same vote.
  std::vector<TrainingShape> bare = shapes;
  for (TrainingShape& shape : bare)
    shape.neighbours.clear ();
  voteMirrorSymmetry (shapes, false);
  voteMirrorSymmetry (bare, false);
  for (std::size_t s = 0; s < shapes.size (); ++s)
    EXPECT_EQ (bare[s].symmetric_vertex, shapes[s].symmetric_vertex) << "pose " << s;
  int mended = 0;
  for (std::size_t s = 0; s < shapes.size (); ++s) {
    const auto voted = keptAndRight (figure, shapes[s].symmetric_vertex);
    EXPECT_GT (voted.first, 0.8) << "pose " << s;
    EXPECT_GT (voted.second, 0.9) << "pose " << s;
    mended += own[s].second < 0.5;
  }
  EXPECT_GT (mended, 0) << "no pose's own mirror-nearest symmetry was wrong: the vote was not tested";
}

TEST (TrainingShape, EachDatasetIsOrientedAndVotedOnItsOwn)
{
  const SyntheticFigure fine (FigureProportions (), 600, 3), coarse (FigureProportions (), 400, 3);
  const Eigen::Matrix3f turn = Eigen::AngleAxisf (0.7f, Eigen::Vector3f::UnitY ()).toRotationMatrix ();
  std::vector<TrainingShape> first, second;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    first.push_back (figureTrainingShape (fine, FigurePose::randomPose (seed, 0.2f), Eigen::Matrix3f::Identity ()));
    // The second dataset's shapes after its first are turned.
    second.push_back (figureTrainingShape (coarse, FigurePose::randomPose (seed + 10, 0.2f),
                                           seed == 1 ? Eigen::Matrix3f::Identity () : turn));
    second.back ().dataset = 1;
  }
  // The datasets interleaved in one list.
  std::vector<TrainingShape> both;
  for (std::size_t s = 0; s < first.size (); ++s) {
    both.push_back (second[s]);
    both.push_back (first[s]);
  }
  const std::vector<std::vector<std::size_t>> members = datasetMembers (both);
  ASSERT_EQ (members.size (), 2u);
  EXPECT_EQ (members[0], (std::vector<std::size_t>{0, 2, 4, 6, 8}));
  EXPECT_EQ (members[1], (std::vector<std::size_t>{1, 3, 5, 7, 9}));

  for (auto* list : {&first, &second, &both}) {
    orientTrainingShapes (*list);
    voteMirrorSymmetry (*list, true);
  }
  for (std::size_t s = 0; s < first.size (); ++s) {
    EXPECT_EQ (both[2 * s].orientation, second[s].orientation) << "shape " << s;
    EXPECT_EQ (both[2 * s + 1].orientation, first[s].orientation) << "shape " << s;
    EXPECT_EQ (both[2 * s].symmetric_vertex, second[s].symmetric_vertex) << "shape " << s;
    EXPECT_EQ (both[2 * s + 1].symmetric_vertex, first[s].symmetric_vertex) << "shape " << s;
  }
  // The second dataset's turned shapes are turned back onto its own first shape.
  EXPECT_EQ (second[0].orientation, Eigen::Matrix3d::Identity ());
  for (std::size_t s = 1; s < second.size (); ++s)
    EXPECT_LT (Eigen::AngleAxisd (second[s].orientation * turn.cast<double> ()).angle (), 0.3) << "shape " << s;
}
