#include <pcl/symmatch/data/dataset.h>
#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/training/training_pair_sampler.h>

#include "common/random.h"
#include "support/benchmark_data.h"
#include "support/test_meshes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>

using namespace pcl::symmatch;
namespace fs = std::filesystem;

namespace {

using Points = MatrixT<float>;

/** The unit icosphere with identity rows and its x-mirror as symmetry rows (the icosphere is
 * symmetric under x -> -x).
 */
DatasetShape
mirroredSphere (int levels)
{
  DatasetShape shape;
  shape.name = "sphere";
  test::icosphere (levels, shape.vertices, shape.triangles);
  const int n = int (shape.vertices.size ());
  shape.rows.resize (std::size_t (n));
  std::iota (shape.rows.begin (), shape.rows.end (), 0);
  shape.symmetry_rows.assign (std::size_t (n), -1);
  for (int v = 0; v < n; ++v) {
    Eigen::Vector3f mirror = shape.vertices[v].getVector3fMap ();
    mirror.x () = -mirror.x ();
    for (int w = 0; w < n; ++w)
      if ((shape.vertices[w].getVector3fMap () - mirror).norm () < 1e-5f)
        shape.symmetry_rows[v] = w;
  }
  return shape;
}

TrainingShape
trainingShape (const DatasetShape& shape)
{
  TrainingShape out;
  std::string error;
  EXPECT_TRUE (makeTrainingShape (shape, out, error)) << error;
  return out;
}

/** Input as it is: the pair's rows are then the sampled vertices themselves. */
InputNormalization
noNormalization ()
{
  InputNormalization normalization;
  normalization.mode = InputNormalization::Mode::NONE;
  return normalization;
}

/** The row of points nearest to p, and its distance. */
std::pair<int, float>
nearestRow (const Points& points, const Eigen::Vector3f& p)
{
  Eigen::Index best;
  const float distance = std::sqrt ((points.rowwise () - p.transpose ()).rowwise ().squaredNorm ().minCoeff (&best));
  return {int (best), distance};
}

/** The vertex of shape at row k of points (un-normalised, un-augmented). */
int
vertexAt (const TrainingShape& shape, const Points& points, int k)
{
  for (int v = 0; v < int (shape.vertices.size ()); ++v)
    if (shape.vertices[v].getVector3fMap ().transpose () == points.row (k))
      return v;
  return -1;
}

TEST (TrainingPairSampler, SameShapeMapsEachPointToItselfOrANearOne)
{
  const TrainingShape shape = trainingShape (mirroredSphere (3));
  for (const Subsampling method : {Subsampling::RANDOM, Subsampling::FARTHEST_POINT}) {
    AugmentationOptions augmentation;
    augmentation.subsampling = method;
    Random random (1);
    TrainingPair<float> pair;
    std::string error;
    ASSERT_TRUE (makeTrainingPair (shape, shape, 300, augmentation, noNormalization (), false, random, pair, error))
        << error;
    ASSERT_EQ (pair.x.rows (), 300);
    ASSERT_EQ (pair.y.rows (), 300);
    ASSERT_EQ (pair.map_xy.size (), 300u);
    EXPECT_TRUE (pair.sym_x.empty ());
    EXPECT_TRUE (pair.sym_y.empty ());
    int same = 0;
    for (int k = 0; k < 300; ++k) {
      ASSERT_GE (vertexAt (shape, pair.x, k), 0);
      const auto [best, distance] = nearestRow (pair.y, pair.x.row (k).transpose ());
      const int j = pair.map_xy[k];
      ASSERT_GE (j, 0);
      ASSERT_LT (j, 300);
      if (distance == 0) {
        EXPECT_EQ (j, best) << k;
        ++same;
      }
      else
        EXPECT_NEAR ((pair.y.row (j) - pair.x.row (k)).norm (), distance, 1e-6f) << k;
    }
    // Two independent samples of 300 of 642 vertices share about 140.
    EXPECT_GT (same, 80) << subsamplingName (method);
    EXPECT_LT (same, 300) << subsamplingName (method);
  }
}

TEST (TrainingPairSampler, NearestSampledPointWithAndWithoutNeighbourLists)
{
  // 20 of 642 points leave most vertices without a sampled neighbour in their lists, so the
  // kd-tree answers; 300 leave almost none. A shape without lists always asks the tree.
  const TrainingShape listed = trainingShape (mirroredSphere (3));
  TrainingShape bare = listed;
  bare.neighbours.clear ();
  for (const int points : {20, 300}) {
    TrainingPair<float> pairs[2];
    for (int variant = 0; variant < 2; ++variant) {
      const TrainingShape& shape = variant == 0 ? listed : bare;
      Random random (9);
      std::string error;
      ASSERT_TRUE (makeTrainingPair (shape, shape, points, AugmentationOptions (), noNormalization (), true, random,
                                     pairs[variant], error))
          << error;
    }
    ASSERT_EQ (pairs[0].x, pairs[1].x);
    ASSERT_EQ (pairs[0].y, pairs[1].y);
    const TrainingPair<float>& pair = pairs[0];
    for (int k = 0; k < points; ++k) {
      Eigen::Vector3f mirror = pair.x.row (k).transpose ();
      mirror.x () = -mirror.x ();
      const float to_image = nearestRow (pair.y, pair.x.row (k).transpose ()).second;
      const float to_mirror = nearestRow (pair.x, mirror).second;
      for (const TrainingPair<float>& p : pairs) {
        EXPECT_NEAR ((p.y.row (p.map_xy[k]) - p.x.row (k)).norm (), to_image, 1e-6f) << points << " " << k;
        EXPECT_NEAR ((p.x.row (p.sym_x[k]).transpose () - mirror).norm (), to_mirror, 1e-6f) << points << " " << k;
      }
    }
  }
}

TEST (TrainingPairSampler, MapFollowsTheRowsAcrossVertexOrders)
{
  const DatasetShape a = mirroredSphere (3);
  const int n = int (a.vertices.size ());
  Random shuffle (2);
  const std::vector<int> order = shuffle.sampleWithoutReplacement (n, n);
  DatasetShape b = a;
  for (int i = 0; i < n; ++i) {
    b.vertices[order[i]] = a.vertices[i];
    b.rows[i] = order[i];
    b.symmetry_rows[i] = order[a.symmetry_rows[i]];
  }
  // Moving b away shows the map follows the rows, not the coordinates.
  for (auto& point : b.vertices)
    point.x += 5;
  const TrainingShape x = trainingShape (a), y = trainingShape (b);
  Random random (3);
  TrainingPair<float> pair;
  std::string error;
  ASSERT_TRUE (makeTrainingPair (x, y, 200, AugmentationOptions (), noNormalization (), true, random, pair, error))
      << error;
  for (int k = 0; k < 200; ++k) {
    Eigen::Vector3f image = pair.x.row (k).transpose ();
    image.x () += 5;
    const float distance = nearestRow (pair.y, image).second;
    EXPECT_NEAR ((pair.y.row (pair.map_xy[k]).transpose () - image).norm (), distance, 1e-5f) << k;
  }
}

TEST (TrainingPairSampler, SymmetryMapsToTheSampledPointNearestTheMirror)
{
  const TrainingShape shape = trainingShape (mirroredSphere (3));
  Random random (4);
  TrainingPair<float> pair;
  std::string error;
  ASSERT_TRUE (
      makeTrainingPair (shape, shape, 250, AugmentationOptions (), noNormalization (), true, random, pair, error))
      << error;
  for (const auto* side : {&pair.x, &pair.y}) {
    const std::vector<int>& sym = side == &pair.x ? pair.sym_x : pair.sym_y;
    ASSERT_EQ (sym.size (), 250u);
    int exact = 0;
    for (int k = 0; k < 250; ++k) {
      Eigen::Vector3f mirror = side->row (k).transpose ();
      mirror.x () = -mirror.x ();
      const auto [best, distance] = nearestRow (*side, mirror);
      EXPECT_NEAR ((side->row (sym[k]).transpose () - mirror).norm (), distance, 1e-5f) << k;
      exact += distance < 1e-5f && sym[k] == best;
    }
    EXPECT_GT (exact, 60);  // the mirror of a sampled point is often sampled too
  }
}

TEST (TrainingPairSampler, NormalisesAndAugmentsWithoutChangingTheGroundTruth)
{
  const TrainingShape shape = trainingShape (mirroredSphere (3));
  Random clean_random (5);
  TrainingPair<float> clean;
  std::string error;
  ASSERT_TRUE (makeTrainingPair (shape, shape, 300, AugmentationOptions (), noNormalization (), true, clean_random,
                                 clean, error))
      << error;

  AugmentationOptions augmentation;
  augmentation.noise = 0.01;
  augmentation.outliers = 0.1;
  augmentation.rotation = 0.3;
  InputNormalization normalization;
  normalization.target_rms = 2.0f;
  Random random (5);
  TrainingPair<float> pair;
  ASSERT_TRUE (makeTrainingPair (shape, shape, 300, augmentation, normalization, true, random, pair, error)) << error;
  // The samples are drawn before the augmentation: the same seed gives the same ground truth.
  EXPECT_EQ (pair.map_xy, clean.map_xy);
  EXPECT_EQ (pair.sym_x, clean.sym_x);
  EXPECT_EQ (pair.sym_y, clean.sym_y);
  for (const Points* points : {&pair.x, &pair.y}) {
    EXPECT_LT (points->colwise ().mean ().norm (), 1e-5f);
    EXPECT_NEAR (std::sqrt (points->rowwise ().squaredNorm ().mean ()), 2.0f, 1e-4f);
  }
  // The network input is not the clean sample scaled: the augmentation changed it.
  const Points centred = clean.x.rowwise () - clean.x.colwise ().mean ();
  const float scale = 2.0f / std::sqrt (centred.rowwise ().squaredNorm ().mean ());
  EXPECT_GT ((pair.x - scale * centred).rowwise ().norm ().mean (), 0.02f);
}

TEST (TrainingPairSampler, MirrorImagesCarryTheGroundTruthThroughTheSymmetry)
{
  // The sphere's symmetry rows with a lopsided body: the mirror image is not the shape itself,
  // so a mirrored point kept with its own ground truth would land on the wrong side.
  DatasetShape lopsided = mirroredSphere (2);
  for (auto& point : lopsided.vertices)
    if (point.x > 0)
      point.getVector3fMap () = Eigen::Vector3f (1.5f * point.x, point.y + 0.2f, point.z);
  const TrainingShape whole = trainingShape (lopsided);
  // A symmetry from the geometry may leave vertices without a symmetric one (-1): a point whose
  // truth passes through one has no partner, and only a run without symmetry maps may take it.
  TrainingShape gaps = whole;
  for (std::size_t v = 0; v < gaps.symmetric_vertex.size (); v += 5)
    gaps.symmetric_vertex[v] = -1;
  const int n = int (whole.vertices.size ());
  AugmentationOptions augmentation;
  augmentation.mirror = 0.5;
  for (const TrainingShape* shape : {&whole, static_cast<const TrainingShape*> (&gaps)}) {
    const bool with_symmetry = shape == &whole;
    int mirrored_clouds = 0, plain_clouds = 0, without_partner = 0;
    for (int seed = 1; seed <= 16; ++seed) {
      Random random{std::uint64_t (seed)};
      TrainingPair<float> pair;
      std::string error;
      // All vertices, in order: point k of a cloud is vertex k or its mirror image.
      ASSERT_TRUE (
          makeTrainingPair (*shape, *shape, n, augmentation, noNormalization (), with_symmetry, random, pair, error))
          << error;
      bool mirrored[2];
      for (int side = 0; side < 2; ++side) {
        const Points& points = side == 0 ? pair.x : pair.y;
        Points plain (n, 3);
        for (int v = 0; v < n; ++v)
          plain.row (v) = shape->vertices[v].getVector3fMap ().transpose ();
        Points mirror = plain;
        mirror.col (0) = -mirror.col (0);
        mirrored[side] = points == mirror;
        ASSERT_TRUE (mirrored[side] || points == plain) << "seed " << seed << ", side " << side;
        (mirrored[side] ? mirrored_clouds : plain_clouds)++;
      }
      for (int k = 0; k < n; ++k) {
        const int part = mirrored[0] ? shape->symmetric_vertex[k] : k;
        const int image = mirrored[1] && part >= 0 ? shape->symmetric_vertex[part] : part;
        EXPECT_EQ (pair.map_xy[k], image) << "seed " << seed << ", point " << k;
        without_partner += image < 0;
        if (with_symmetry) {
          EXPECT_EQ (pair.sym_x[k], shape->symmetric_vertex[k]) << "seed " << seed << ", point " << k;
          EXPECT_EQ (pair.sym_y[k], shape->symmetric_vertex[k]) << "seed " << seed << ", point " << k;
        }
      }
      EXPECT_EQ (pair.sym_x.empty (), !with_symmetry);
    }
    EXPECT_GT (mirrored_clouds, 5);
    EXPECT_GT (plain_clouds, 5);
    EXPECT_EQ (without_partner > 0, !with_symmetry);
  }
}

TEST (TrainingPairSampler, PartialCloudsKeepTheirGroundTruthAndLoseMissingPartners)
{
  // The first cloud of a pair cut or holed, the second whole: every point of the first keeps
  // its partner, and a point whose mirror partner was cut away has none.
  const TrainingShape shape = trainingShape (mirroredSphere (3));
  const int n = int (shape.vertices.size ());
  AugmentationOptions augmentation;
  augmentation.partial = 1.0;
  int smaller = 0, without_partner = 0;
  for (const Subsampling method : {Subsampling::RANDOM, Subsampling::SURFACE})
    for (int seed = 1; seed <= 12; ++seed) {
      augmentation.subsampling = method;
      Random random{std::uint64_t (seed)};
      TrainingPair<float> pair;
      std::string error;
      ASSERT_TRUE (makeTrainingPair (shape, shape, n, augmentation, noNormalization (), true, random, pair, error))
          << error;
      ASSERT_EQ (pair.y.rows (), n);
      ASSERT_EQ (pair.map_xy.size (), std::size_t (pair.x.rows ()));
      ASSERT_EQ (pair.sym_x.size (), std::size_t (pair.x.rows ()));
      smaller += pair.x.rows () < n;
      EXPECT_TRUE (std::none_of (pair.sym_y.begin (), pair.sym_y.end (), [] (int v) { return v < 0; }));
      for (int k = 0; k < int (pair.x.rows ()); ++k) {
        ASSERT_GE (pair.map_xy[k], 0);
        without_partner += pair.sym_x[k] < 0;
        if (method != Subsampling::RANDOM)
          continue;
        // All the kept vertices: each is mapped to itself in the whole cloud, and has a mirror
        // partner exactly when its mirror image was kept, which is then that partner.
        EXPECT_EQ (pair.y.row (pair.map_xy[k]), pair.x.row (k)) << "seed " << seed << ", point " << k;
        Eigen::Vector3f mirror = pair.x.row (k).transpose ();
        mirror.x () = -mirror.x ();
        const bool kept = nearestRow (pair.x, mirror).second < 1e-5f;
        EXPECT_EQ (pair.sym_x[k] >= 0, kept) << "seed " << seed << ", point " << k;
        if (kept && pair.sym_x[k] >= 0)
          EXPECT_LT ((pair.x.row (pair.sym_x[k]).transpose () - mirror).norm (), 1e-5f);
      }
    }
  EXPECT_EQ (smaller, 12);  // with random subsampling every cloud asks for all vertices
  EXPECT_GT (without_partner, 0);

  // Without -partial the stream is as it was: the pair of the same seed is whole.
  augmentation.partial = 0.0;
  augmentation.subsampling = Subsampling::RANDOM;
  Random random (3);
  TrainingPair<float> whole;
  std::string error;
  ASSERT_TRUE (makeTrainingPair (shape, shape, n, augmentation, noNormalization (), true, random, whole, error));
  EXPECT_EQ (whole.x.rows (), n);
  EXPECT_TRUE (std::none_of (whole.sym_x.begin (), whole.sym_x.end (), [] (int v) { return v < 0; }));
}

TEST (TrainingPairSampler, WithoutMirroringNothingIsDrawnBeforeTheSample)
{
  // So that a run without mirroring draws the pairs it drew before the option existed.
  const TrainingShape shape = trainingShape (mirroredSphere (2));
  Random random (9), reference (9);
  TrainingPair<float> pair;
  std::string error;
  ASSERT_TRUE (
      makeTrainingPair (shape, shape, 100, AugmentationOptions (), noNormalization (), true, random, pair, error))
      << error;
  const std::vector<int> sx = subsample (shape.vertices, 100, Subsampling::RANDOM, reference);
  for (int k = 0; k < 100; ++k)
    EXPECT_EQ (pair.x.row (k), shape.vertices[sx[k]].getVector3fMap ().transpose ()) << k;
}

TEST (TrainingPairSampler, DeterministicForASeed)
{
  const TrainingShape shape = trainingShape (mirroredSphere (2));
  AugmentationOptions augmentation;
  augmentation.noise = 0.01;
  std::string error;
  TrainingPair<float> a, b, c;
  Random ra (7), rb (7), rc (8);
  ASSERT_TRUE (makeTrainingPair (shape, shape, 100, augmentation, InputNormalization (), true, ra, a, error));
  ASSERT_TRUE (makeTrainingPair (shape, shape, 100, augmentation, InputNormalization (), true, rb, b, error));
  ASSERT_TRUE (makeTrainingPair (shape, shape, 100, augmentation, InputNormalization (), true, rc, c, error));
  EXPECT_EQ (a.x, b.x);
  EXPECT_EQ (a.y, b.y);
  EXPECT_EQ (a.map_xy, b.map_xy);
  EXPECT_EQ (a.sym_x, b.sym_x);
  EXPECT_NE (a.x, c.x);
}

TEST (TrainingPairSampler, BadInputIsAnError)
{
  const DatasetShape sphere = mirroredSphere (1);  // 42 vertices
  const TrainingShape good = trainingShape (sphere);
  DatasetShape plain = sphere;
  plain.symmetry_rows.clear ();
  DatasetShape fewer_rows = sphere;
  fewer_rows.rows.pop_back ();
  fewer_rows.symmetry_rows.pop_back ();
  struct Case
  {
    TrainingShape x, y;
    int points = 20;
    AugmentationOptions augmentation;
    InputNormalization normalization;
  };
  std::vector<Case> cases (12, Case{good, good});
  cases[0].points = 43;
  cases[1].points = 0;
  cases[2].x = trainingShape (plain);  // symmetry asked for but absent
  cases[3].y = trainingShape (fewer_rows);
  cases[4].augmentation.outliers = 1;
  cases[5].normalization.target_rms = 0;
  cases[6].x.row_of_vertex[3] = int (sphere.rows.size ());
  cases[7].y.row_vertex[2] = -1;
  cases[8].x.vertices[1].x = std::numeric_limits<float>::quiet_NaN ();
  cases[9].y.symmetric_vertex[0] = 42;
  cases[10].y = trainingShape (plain);  // mirror images need the symmetry, even when not asked for
  cases[10].augmentation.mirror = 0.5;
  cases[11].x.symmetric_vertex[4] = -1;  // symmetry maps need every symmetric vertex
  for (std::size_t i = 0; i < cases.size (); ++i) {
    Random random (1);
    TrainingPair<float> pair;
    pair.map_xy = {7};
    std::string error;
    EXPECT_FALSE (makeTrainingPair (cases[i].x, cases[i].y, cases[i].points, cases[i].augmentation,
                                    cases[i].normalization, i != 10, random, pair, error))
        << "case " << i;
    EXPECT_FALSE (error.empty ()) << "case " << i;
    EXPECT_EQ (error.find ('\n'), std::string::npos);
    EXPECT_EQ (pair.map_xy, std::vector<int>{7}) << "case " << i;
  }
  // Without symmetry a shape without symmetric vertices is fine, and all vertices may be taken.
  Random random (1);
  TrainingPair<float> pair;
  std::string error;
  EXPECT_TRUE (makeTrainingPair (trainingShape (plain), good, 42, AugmentationOptions (), InputNormalization (), false,
                                 random, pair, error))
      << error;
}

TEST (RealData, FaustRemeshedPairHasSaneGroundTruth)
{
  const std::string root = benchmarkData ();
  if (root.empty ())
    GTEST_SKIP () << "benchmark data not found (set SYMMATCH_DATA to the folder holding faust_r/)";
  DatasetDescription dataset;
  std::string error;
  ASSERT_TRUE (describeDataset (root, "faust_r", dataset, error)) << error;
  // tr_reg_000 and tr_reg_001: one person (FAUST numbers ten poses per person) in two poses.
  TrainingShape x, y;
  for (const auto& [index, out] : {std::pair<std::size_t, TrainingShape*>{0, &x}, {1, &y}}) {
    DatasetShape shape;
    ASSERT_TRUE (loadDatasetShape (dataset, index, shape, error)) << error;
    ASSERT_TRUE (makeTrainingShape (shape, *out, error)) << error;
  }
  AugmentationOptions augmentation;
  InputNormalization normalization;
  Random random (1);
  TrainingPair<float> pair;
  ASSERT_TRUE (makeTrainingPair (x, y, 3000, augmentation, normalization, true, random, pair, error)) << error;
  ASSERT_EQ (pair.x.rows (), 3000);
  ASSERT_EQ (pair.sym_x.size (), 3000u);
  const float height = pair.x.col (1).maxCoeff () - pair.x.col (1).minCoeff ();

  // The symmetric partner of a point is near its mirror image (x -> -x through the centroid,
  // where normalisation put the origin).
  double mirror_gap = 0;
  for (int k = 0; k < 3000; ++k) {
    Eigen::RowVector3f mirror = pair.x.row (k);
    mirror.x () = -mirror.x ();
    mirror_gap += (pair.x.row (pair.sym_x[k]) - mirror).norm ();
  }
  EXPECT_LT (mirror_gap / 3000 / height, 0.03);

  // The map and the symmetries commute, as ground truth must: sym_y (map_xy (k)) is near
  // map_xy (sym_x (k)) on y.
  double commute_gap = 0;
  for (int k = 0; k < 3000; ++k)
    commute_gap += (pair.y.row (pair.sym_y[pair.map_xy[k]]) - pair.y.row (pair.map_xy[pair.sym_x[k]])).norm ();
  EXPECT_LT (commute_gap / 3000 / height, 0.02);

  // Corresponding points of one person keep their height and their side in both poses (the
  // poses move arms and legs; a map to the symmetric points would turn the side around).
  for (const int axis : {1, 0}) {
    Eigen::VectorXf in_x = pair.x.col (axis), in_y (3000);
    for (int k = 0; k < 3000; ++k)
      in_y[k] = pair.y (pair.map_xy[k], axis);
    const Eigen::VectorXf cx = in_x.array () - in_x.mean (), cy = in_y.array () - in_y.mean ();
    EXPECT_GT (cx.dot (cy) / (cx.norm () * cy.norm ()), axis == 1 ? 0.95 : 0.6) << "axis " << axis;
  }
}

}  // namespace

TEST (TrainingPairSampler, TheFrameOfTheShapesOrientationIsTheOneTrainedOn)
{
  // A figure standing as the library frame has it, turned by a known rotation: of the
  // principal frame's turns, the one the orientation names brings it back to standing.
  const SyntheticFigure figure (FigureProportions (), 500, 3);
  const Eigen::MatrixXf upright = figure.computePoints (FigurePose ());
  InputNormalization normalization;
  normalization.mode = InputNormalization::Mode::PRINCIPAL_FRAME;
  normalization.target_rms = 1.0f;
  for (const double angle : {0.0, 1.0, 2.0, 3.0}) {
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd (angle, Eigen::Vector3d (0.3, 1.0, -0.2).normalized ()).toRotationMatrix ();
    const Eigen::MatrixXf turned = (upright.cast<double> () * turn.transpose ()).cast<float> ();
    Eigen::MatrixXf input;
    ASSERT_TRUE (orientedInput (turned, normalization, turn.transpose (), input));
    // Each coordinate of the input follows the upright figure's own (centred, scaled).
    const Eigen::MatrixXf centred = upright.rowwise () - upright.colwise ().mean ();
    for (int c = 0; c < 3; ++c) {
      const float correlation = input.col (c).normalized ().dot (centred.col (c).normalized ());
      EXPECT_GT (correlation, 0.9f) << "angle " << angle << ", axis " << c;
    }
  }
  Eigen::MatrixXf input;
  EXPECT_FALSE (orientedInput (Eigen::MatrixXf::Ones (5, 3), normalization, Eigen::Matrix3d::Identity (), input));
}

TEST (TrainingPairSampler, SurfacePointsTakeThePartOfTheirNearestCorner)
{
  // Points on the sphere's triangles, mapped across to a moved copy of it: each to a point
  // of the copy near its own corner vertex, moved; the symmetry likewise, through the mirror.
  const DatasetShape a = mirroredSphere (3);
  DatasetShape b = a;
  for (auto& point : b.vertices)
    point.x += 5;
  const TrainingShape x = trainingShape (a), y = trainingShape (b);
  EXPECT_EQ (x.triangles.size (), a.triangles.size ());
  AugmentationOptions surface;
  surface.subsampling = Subsampling::SURFACE;
  // More points than the sphere has vertices: a surface has as many as are asked for.
  const int count = int (a.vertices.size ()) + 300;
  Random random (4);
  TrainingPair<float> pair;
  std::string error;
  ASSERT_TRUE (makeTrainingPair (x, y, count, surface, noNormalization (), true, random, pair, error)) << error;
  ASSERT_EQ (pair.x.rows (), count);
  ASSERT_EQ (pair.y.rows (), count);
  // The edge of this icosphere is about 0.15: a point is within one of its corner, and
  // its image within about two of the moved corner.
  int off_vertices = 0, near_images = 0, near_mirrors = 0;
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3f p = pair.x.row (k).transpose ();
    EXPECT_NEAR (p.norm (), 1.0f, 0.05f);  // on the surface (the triangles' chords lie inside)
    int corner = -1;
    float nearest = 1e9f;
    for (int v = 0; v < int (a.vertices.size ()); ++v) {
      const float d = (a.vertices[v].getVector3fMap () - p).norm ();
      if (d < nearest) {
        nearest = d;
        corner = v;
      }
    }
    off_vertices += nearest > 1e-4f;
    Eigen::Vector3f image = a.vertices[corner].getVector3fMap ();
    image.x () += 5;
    near_images += (pair.y.row (pair.map_xy[k]).transpose () - image).norm () < 0.3f;
    near_mirrors +=
        (pair.x.row (pair.sym_x[k]).transpose () - a.vertices[a.symmetry_rows[corner]].getVector3fMap ()).norm () <
        0.3f;
  }
  EXPECT_GT (off_vertices, count * 9 / 10);
  EXPECT_EQ (near_images, count);
  EXPECT_EQ (near_mirrors, count);

  // Uneven density is drawn from the run's stream only when asked for, and only on surfaces.
  AugmentationOptions uneven = surface;
  uneven.uneven = 1.0;
  Random again (4);
  TrainingPair<float> denser;
  ASSERT_TRUE (makeTrainingPair (x, y, count, uneven, noNormalization (), true, again, denser, error)) << error;
  EXPECT_FALSE (denser.x.isApprox (pair.x));
  AugmentationOptions refused;
  refused.uneven = 0.5;
  EXPECT_FALSE (checkAugmentation (refused, error));
  EXPECT_NE (std::string::npos, error.find ("needs surface subsampling")) << error;
  refused = surface;
  refused.uneven = 1.5;
  EXPECT_FALSE (checkAugmentation (refused, error));
  DatasetShape flat = a;
  flat.triangles.clear ();
  EXPECT_FALSE (
      makeTrainingPair (trainingShape (flat), y, 100, surface, noNormalization (), false, random, pair, error));
  EXPECT_NE (std::string::npos, error.find ("sphere")) << error;
}
