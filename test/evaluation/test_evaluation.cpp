#include <pcl/symmatch/default_model.h>
#include <pcl/symmatch/evaluation/evaluation.h>
#include <pcl/symmatch/geometry/laplace_beltrami.h>
#include <pcl/symmatch/geometry/reflection.h>
#include <pcl/symmatch/matching/nearest_rows.h>
#include <pcl/symmatch/model_file.h>

#include "support/temporary_directory.h"
#include "support/test_datasets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <numeric>

using namespace pcl::symmatch;
using test::Cloud;
using test::Triangles;
namespace fs = std::filesystem;

namespace {

/** \brief The mean of a cloud's points. */
Eigen::Vector3f
meanPoint (const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  Eigen::Vector3f mean = Eigen::Vector3f::Zero ();
  for (const pcl::PointXYZ& point : cloud)
    mean += point.getVector3fMap () / float (cloud.size ());
  return mean;
}

using Pairs = std::vector<std::pair<std::size_t, std::size_t>>;

/** \brief The pairs of a plan as dataset positions. */
Pairs
datasetPairs (const EvaluationPlan& plan)
{
  Pairs pairs;
  for (const EvaluationPair& pair : plan.pairs)
    pairs.emplace_back (plan.shapes[pair.source], plan.shapes[pair.target]);
  return pairs;
}

/** \brief The small datasets of test_datasets.h, described. */
class EvaluationTest : public ::testing::Test
{
protected:
  void
  SetUp () override
  {
    ASSERT_FALSE (directory_.path ().empty ());
    test::icosphere (2, sphere_, triangles_);
    std::string error;
    ASSERT_TRUE (
        describeDatasetFolder (test::writePoses (directory_.path (), sphere_, triangles_).string (), poses_, error))
        << error;
    ASSERT_TRUE (describeDatasetFolder (test::writeRemeshed (directory_.path (), sphere_, triangles_).string (),
                                        remeshed_, error))
        << error;
  }

  /** \brief Plans and evaluates; the result, or a failure. */
  EvaluationResult
  evaluate (const DatasetDescription& dataset, const EvaluationOptions& options, std::size_t pair_limit = 0)
  {
    EvaluationPlan plan;
    EvaluationResult result;
    std::string error;
    EXPECT_TRUE (planEvaluation (dataset, options.task, false, pair_limit, plan, error)) << error;
    EXPECT_TRUE (evaluateMatches (dataset, plan, options, result, error)) << error;
    return result;
  }

  test::TemporaryDirectory directory_{"test_evaluation"};
  Cloud sphere_;
  Triangles triangles_;
  DatasetDescription poses_, remeshed_;
};

}  // namespace

TEST (SpreadPairs, TakesEvenlySpacedItemsOfTheList)
{
  Pairs pairs;
  for (std::size_t i = 0; i < 10; ++i)
    pairs.emplace_back (i, i + 1);
  EXPECT_EQ (spreadPairs (pairs, 4), (Pairs{{0, 1}, {2, 3}, {5, 6}, {7, 8}}));
  EXPECT_EQ (spreadPairs (pairs, 1), (Pairs{{0, 1}}));
  EXPECT_EQ (spreadPairs (pairs, 0), pairs);
  EXPECT_EQ (spreadPairs (pairs, 10), pairs);
  EXPECT_EQ (spreadPairs (pairs, 25), pairs);
}

TEST_F (EvaluationTest, PlansTheTestPairsOfASplit)
{
  // Ten shapes, the last two (p8, p9) test: both ordered pairs, the shapes in first-use order.
  EvaluationPlan plan;
  std::string error;
  ASSERT_TRUE (planEvaluation (poses_, EvaluationTask::MATCH, false, 0, plan, error)) << error;
  EXPECT_EQ (plan.shapes, (std::vector<std::size_t>{8, 9}));
  EXPECT_EQ (datasetPairs (plan), (Pairs{{8, 9}, {9, 8}}));
  EXPECT_EQ (plan.pairs[0].source, 0u);
  EXPECT_EQ (plan.pairs[0].target, 1u);

  // The training split: the 56 ordered pairs of its 8 shapes, or 3 of them spread over the list.
  ASSERT_TRUE (planEvaluation (poses_, EvaluationTask::MATCH, true, 0, plan, error)) << error;
  EXPECT_EQ (plan.pairs.size (), 56u);
  EXPECT_EQ (plan.shapes.size (), 8u);
  DatasetDescription train = poses_;
  train.test = poses_.train;
  EXPECT_EQ (datasetPairs (plan), testPairs (train));
  ASSERT_TRUE (planEvaluation (poses_, EvaluationTask::MATCH, true, 3, plan, error)) << error;
  EXPECT_EQ (datasetPairs (plan), spreadPairs (testPairs (train), 3));
  EXPECT_EQ (datasetPairs (plan), (Pairs{{0, 1}, {2, 5}, {5, 2}}));
  EXPECT_EQ (plan.shapes, (std::vector<std::size_t>{0, 1, 2, 5}));
}

TEST_F (EvaluationTest, PlansSymmetryAsShapesPairedWithThemselves)
{
  EvaluationPlan plan;
  std::string error;
  ASSERT_TRUE (planEvaluation (remeshed_, EvaluationTask::SYMMETRY, false, 0, plan, error)) << error;
  EXPECT_EQ (datasetPairs (plan), (Pairs{{8, 8}, {9, 9}}));
  EXPECT_EQ (plan.shapes.size (), 2u);
  ASSERT_TRUE (planEvaluation (remeshed_, EvaluationTask::SYMMETRY, true, 2, plan, error)) << error;
  EXPECT_EQ (datasetPairs (plan), (Pairs{{0, 0}, {4, 4}}));

  // Refused, the plan kept: symmetry without its ground truth, a split without shapes.
  EXPECT_FALSE (planEvaluation (poses_, EvaluationTask::SYMMETRY, false, 0, plan, error));
  EXPECT_EQ (error, "poses has no symmetry ground truth (.sym.vts files)");
  DatasetDescription empty = poses_;
  empty.test.clear ();
  EXPECT_FALSE (planEvaluation (empty, EvaluationTask::MATCH, false, 0, plan, error));
  EXPECT_EQ (error, "poses has no test pairs");
  EXPECT_EQ (datasetPairs (plan), (Pairs{{0, 0}, {4, 4}}));
}

TEST (PairErrors, OfKnownMapsOnASphere)
{
  Cloud sphere;
  Triangles triangles;
  test::icosphere (3, sphere, triangles);
  std::vector<int> rows;
  for (int v = 0; v < int (sphere.size ()); v += 7)
    rows.push_back (v);
  GeodesicError measure;
  std::string error;
  ASSERT_TRUE (measure.compute (sphere, triangles, rows, error)) << error;

  // Every point to itself: no error; every point to its antipode: half a great circle over
  // sqrt (4 pi); half of them each way: half of that on average.
  std::vector<int> identity (sphere.size ()), opposite (sphere.size ()), mixed (sphere.size ());
  std::iota (identity.begin (), identity.end (), 0);
  for (int v = 0; v < int (sphere.size ()); ++v) {
    opposite[v] = test::antipode (sphere, v);
    mixed[v] = v % 2 ? opposite[v] : v;
  }
  const double half_circle = M_PI / std::sqrt (4.0 * M_PI);
  std::vector<float> errors;
  ASSERT_TRUE (pairErrors (measure, identity, rows, rows, errors, error)) << error;
  ASSERT_EQ (errors.size (), rows.size ());
  EXPECT_NEAR (meanError (errors), 0.0, 1e-3);
  EXPECT_NEAR (medianError (errors), 0.0, 1e-3);
  ASSERT_TRUE (pairErrors (measure, opposite, rows, rows, errors, error)) << error;
  for (float e : errors)
    EXPECT_NEAR (e, half_circle, 0.02);
  EXPECT_NEAR (meanError (errors), half_circle, 0.02);
  ASSERT_TRUE (pairErrors (measure, mixed, rows, rows, errors, error)) << error;
  std::size_t odd = 0;
  for (std::size_t i = 0; i < rows.size (); ++i) {
    odd += rows[i] % 2;
    EXPECT_NEAR (errors[i], rows[i] % 2 ? half_circle : 0.0, 0.02) << "row " << i;
  }
  EXPECT_NEAR (meanError (errors), half_circle * double (odd) / double (rows.size ()), 0.02);

  // The map is indexed by the source's rows; the predicted points must lie on the target.
  EXPECT_FALSE (pairErrors (measure, std::vector<int> (10, 0), rows, rows, errors, error));
  EXPECT_NE (error.find ("names no point of the map"), std::string::npos) << error;
  EXPECT_FALSE (
      pairErrors (measure, std::vector<int> (sphere.size (), int (sphere.size ())), rows, rows, errors, error));
}

TEST (AccuracyCurve, OfKnownErrors)
{
  const std::vector<double> thresholds = accuracyThresholds ();
  ASSERT_EQ (thresholds.size (), 101u);
  EXPECT_EQ (thresholds.front (), 0.0);
  EXPECT_DOUBLE_EQ (thresholds[1], 0.0025);
  EXPECT_DOUBLE_EQ (thresholds[40], 0.1);
  EXPECT_EQ (thresholds.back (), 0.25);

  // At most t, in any order: the threshold itself counts.
  const std::vector<float> errors = {0.3f, 0.0f, 0.1f, 0.0025f, 0.001f};
  const std::vector<double> curve = accuracyCurve (errors);
  ASSERT_EQ (curve.size (), thresholds.size ());
  EXPECT_EQ (curve[0], 0.2);
  EXPECT_EQ (curve[1], 0.6);
  EXPECT_EQ (curve[39], 0.6);
  EXPECT_EQ (curve[40], 0.8);
  EXPECT_EQ (curve[100], 0.8);
  EXPECT_TRUE (std::is_sorted (curve.begin (), curve.end ()));

  EXPECT_NEAR (meanError (errors), 0.4035 / 5.0, 1e-7);
  EXPECT_FLOAT_EQ (medianError (errors), 0.0025f);
  EXPECT_FLOAT_EQ (medianError ({4.0f, 1.0f, 3.0f, 2.0f}), 3.0f);  // the upper middle
  EXPECT_EQ (medianError ({}), 0.0);
}

TEST (SurfaceArea, OfTheUnitSquareAndASphere)
{
  Cloud cloud;
  Triangles triangles;
  test::flatGrid (4, cloud, triangles);
  EXPECT_NEAR (surfaceArea (cloud, triangles), 1.0, 1e-6);
  test::icosphere (3, cloud, triangles);
  MeshLaplacian laplacian;
  std::string error;
  ASSERT_TRUE (meshLaplacian (cloud, triangles, laplacian, error)) << error;
  EXPECT_NEAR (surfaceArea (cloud, triangles), laplacian.area, 1e-5 * laplacian.area);
  EXPECT_EQ (surfaceArea (cloud, triangles), laplacian.area);  // one computation serves both
}

TEST (ReflectThroughCentroid, KeepsThePointOrder)
{
  Cloud cloud;
  cloud.push_back ({1.0f, 2.0f, 3.0f});
  cloud.push_back ({3.0f, -2.0f, 5.0f});
  Cloud reflected;
  ASSERT_TRUE (reflectThroughCentroid (cloud, 0, reflected));
  ASSERT_EQ (reflected.size (), 2u);
  EXPECT_EQ (reflected[0].getVector3fMap (), Eigen::Vector3f (3.0f, 2.0f, 3.0f));
  EXPECT_EQ (reflected[1].getVector3fMap (), Eigen::Vector3f (1.0f, -2.0f, 5.0f));
  ASSERT_TRUE (reflectThroughCentroid (cloud, 2, cloud));
  EXPECT_EQ (cloud[0].getVector3fMap (), Eigen::Vector3f (1.0f, 2.0f, 5.0f));
  Cloud nothing;
  nothing.push_back ({NAN, 0.0f, 0.0f});
  nothing.is_dense = false;
  EXPECT_FALSE (reflectThroughCentroid (nothing, 0, reflected));
  EXPECT_EQ (reflected.size (), 2u);
}

TEST (DescriptorMethods, NamesReadBack)
{
  for (DescriptorMethod method :
       {DescriptorMethod::LEARNED, DescriptorMethod::FPFH, DescriptorMethod::SHOT, DescriptorMethod::TRIVIAL}) {
    DescriptorMethod read;
    ASSERT_TRUE (parseDescriptorMethod (descriptorMethodName (method), read));
    EXPECT_EQ (read, method);
  }
  DescriptorMethod read;
  EXPECT_FALSE (parseDescriptorMethod ("sift", read));
  EXPECT_FALSE (parseDescriptorMethod ("Trivial", read));
}

TEST_F (EvaluationTest, TrivialMatchIsExactOnShiftedShapes)
{
  // p8 and p9 differ by a shift only: centred, each point's nearest point is itself.
  EvaluationOptions options;
  options.methods = {DescriptorMethod::TRIVIAL};
  options.threads = 2;
  std::vector<std::string> stages;
  EvaluationPlan plan;
  EvaluationResult result;
  std::string error;
  ASSERT_TRUE (planEvaluation (poses_, options.task, false, 0, plan, error)) << error;
  ASSERT_TRUE (evaluateMatches (poses_, plan, options, result, error,
                                [&] (const std::string& stage, std::size_t done, std::size_t total) {
                                  if (done == 0)
                                    stages.push_back (stage);
                                  EXPECT_LE (done, total) << stage;
                                }))
      << error;
  EXPECT_EQ (stages, (std::vector<std::string>{"shape descriptors", "pair maps"}));
  EXPECT_EQ (result.shape_names, (std::vector<std::string>{"p8", "p9"}));
  EXPECT_EQ (result.targets, 2u);
  EXPECT_EQ (result.geodesics_loaded, 0u);
  ASSERT_EQ (result.variants.size (), 1u);
  const EvaluationVariant& trivial = result.variants[0];
  EXPECT_EQ (trivial.name, "trivial");
  EXPECT_EQ (trivial.pair_means, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ (trivial.pair_medians, (std::vector<double>{0.0, 0.0}));
  EXPECT_EQ (trivial.mean, 0.0);
  EXPECT_EQ (trivial.curve.front (), 1.0);

  // The reports of it.
  EXPECT_NE (evaluationTable (result, "poses").find ("| poses | match | trivial | 2 | 0.00 | 0.0 | 0.00 |"),
             std::string::npos);
  EXPECT_EQ (evaluationCsv (result, "poses"), "dataset,task,method,source,target,mean_error,median_error\n"
                                              "poses,match,trivial,p8,p9,0.000000,0.000000\n"
                                              "poses,match,trivial,p9,p8,0.000000,0.000000\n");
  const std::string curves = accuracyCurvesCsv (result);
  EXPECT_EQ (curves.substr (0, curves.find ('\n', curves.find ('\n') + 1)), "threshold,trivial\n0.000000,1.000000");
  EXPECT_EQ (std::count (curves.begin (), curves.end (), '\n'), 102);
}

TEST_F (EvaluationTest, LearnedMatchAgreesWithItsParts)
{
  const std::string path = getDefaultModelPath ();
  if (path.empty ())
    GTEST_SKIP () << "no default model";
  std::string error;
  EvaluationOptions options;
  options.descriptors.model = loadModel (path, error);
  ASSERT_TRUE (options.descriptors.model) << error;
  options.methods = {DescriptorMethod::TRIVIAL, DescriptorMethod::LEARNED};
  options.descriptors.threads = options.threads = 2;
  // The ellipsoids are the same under 4 of the principal frame's 8 turns, so a chosen turn is
  // any of them, and two shifted copies may get two: they stand in the training shapes' axes.
  options.descriptors.frame_choice = FrameChoice::INPUT_AXES;
  const EvaluationResult result = evaluate (poses_, options);
  ASSERT_EQ (result.variants.size (), 2u);
  const EvaluationVariant& learned = result.variants[1];
  EXPECT_EQ (learned.name, "learned");
  EXPECT_EQ (learned.method, 1u);

  // p8 -> p9 by hand: descriptors, nearest rows, the errors on p9.
  DatasetShape p8, p9;
  ASSERT_TRUE (loadDatasetShape (poses_, 8, p8, error)) << error;
  ASSERT_TRUE (loadDatasetShape (poses_, 9, p9, error)) << error;
  Eigen::MatrixXf source, target;
  ASSERT_TRUE (describePoints (DescriptorMethod::LEARNED, std::make_shared<Cloud> (p8.vertices), 1.0,
                               options.descriptors, source, error))
      << error;
  ASSERT_TRUE (describePoints (DescriptorMethod::LEARNED, std::make_shared<Cloud> (p9.vertices), 1.0,
                               options.descriptors, target, error))
      << error;
  EXPECT_EQ (source.rows (), Eigen::Index (p8.vertices.size ()));
  EXPECT_EQ (source.cols (), 20);
  std::vector<int> map;
  nearestRows (source, target, map);
  GeodesicError measure;
  ASSERT_TRUE (measure.compute (p9.vertices, p9.triangles, p9.rows, error)) << error;
  std::vector<float> errors;
  ASSERT_TRUE (pairErrors (measure, map, p8.rows, p9.rows, errors, error)) << error;
  EXPECT_EQ (learned.pair_means[0], meanError (errors));
  EXPECT_EQ (learned.pair_medians[0], medianError (errors));
  EXPECT_GE (learned.mean, 0.0);
  EXPECT_LT (learned.mean, 0.1);
  EXPECT_GT (learned.seconds_per_pair, 0.0);
}

TEST_F (EvaluationTest, SymmetryWithZoomOutOnTheMirrorImage)
{
  // An ellipsoid's mirror image is itself: the trivial symmetry map is exact, and stays so refined.
  EvaluationOptions options;
  options.task = EvaluationTask::SYMMETRY;
  options.methods = {DescriptorMethod::TRIVIAL};
  options.zoomout = true;
  options.zoomout_options.k_start = 6;
  options.zoomout_options.k_end = 16;
  const EvaluationResult result = evaluate (remeshed_, options);
  ASSERT_EQ (result.variants.size (), 2u);
  EXPECT_EQ (result.variants[0].name, "trivial");
  EXPECT_EQ (result.variants[1].name, "trivial+zo");
  EXPECT_TRUE (result.variants[1].zoomout);
  for (const EvaluationVariant& variant : result.variants) {
    EXPECT_NEAR (variant.mean, 0.0, 1e-6) << variant.name;
    EXPECT_EQ (variant.curve.front (), 1.0) << variant.name;
  }
  EXPECT_NE (evaluationTable (result, "remeshed").find ("| shapes | mean x100 |"), std::string::npos);
  EXPECT_NE (evaluationCsv (result, "remeshed").find ("remeshed,symmetry,trivial+zo,r8,r8,"), std::string::npos);
}

TEST_F (EvaluationTest, NoisyInputsAreSeeded)
{
  // Points close enough for the noise to swap neighbours (642 of them).
  Cloud sphere;
  Triangles triangles;
  test::icosphere (3, sphere, triangles);
  DatasetDescription poses;
  std::string error;
  ASSERT_TRUE (describeDatasetFolder (test::writePoses (directory_.path () + "/fine", sphere, triangles).string (),
                                      poses, error))
      << error;
  EvaluationOptions options;
  options.methods = {DescriptorMethod::TRIVIAL};
  options.noisy = true;
  options.noise_seed = 3;
  const EvaluationResult first = evaluate (poses, options), again = evaluate (poses, options);
  ASSERT_EQ (first.variants.size (), 1u);
  EXPECT_GT (first.variants[0].mean, 0.0);  // the noise moves points off their match
  EXPECT_EQ (again.variants[0].pair_means, first.variants[0].pair_means);
  options.noise_seed = 4;
  EXPECT_NE (evaluate (poses, options).variants[0].pair_means, first.variants[0].pair_means);
}

TEST_F (EvaluationTest, ErrorsNameTheCulprit)
{
  EvaluationOptions options;
  options.methods = {DescriptorMethod::LEARNED};  // without a model
  EvaluationPlan plan;
  EvaluationResult result;
  std::string error;
  ASSERT_TRUE (planEvaluation (poses_, options.task, false, 0, plan, error)) << error;
  EXPECT_FALSE (evaluateMatches (poses_, plan, options, result, error));
  EXPECT_EQ (error.rfind ("learned, shape p8: ", 0), 0u) << error;
  options.methods.clear ();
  EXPECT_FALSE (evaluateMatches (poses_, plan, options, result, error));
  options.methods = {DescriptorMethod::TRIVIAL};
  plan.pairs.push_back ({0, 2});
  EXPECT_FALSE (evaluateMatches (poses_, plan, options, result, error));
  EXPECT_EQ (error, "a pair names no shape of the plan");
}

TEST (Perturbation, NamesLabelsAndChecks)
{
  for (InputRotation rotation : {InputRotation::NONE, InputRotation::YAW, InputRotation::SO3}) {
    InputRotation read = InputRotation::YAW;
    EXPECT_TRUE (parseInputRotation (inputRotationName (rotation), read) && read == rotation);
  }
  InputRotation kept = InputRotation::YAW;
  EXPECT_FALSE (parseInputRotation ("spin", kept));
  EXPECT_EQ (kept, InputRotation::YAW);

  EvaluationOptions options;
  std::string error;
  options.motion_seed = 3;
  EXPECT_EQ (perturbationLabel (options), "");  // a seed of nothing perturbs nothing
  EXPECT_TRUE (checkPerturbation (options, error)) << error;
  options.rotation = InputRotation::YAW;
  EXPECT_EQ (perturbationLabel (options), " yaw seed 3");
  options.motion_seed = 0;
  options.rotation = InputRotation::SO3;
  options.resample = 10000;
  options.density.uneven = true;
  EXPECT_EQ (perturbationLabel (options), " so3 resample 10000 uneven");
  EXPECT_TRUE (checkPerturbation (options, error)) << error;
  options.resample = 0;
  EXPECT_FALSE (checkPerturbation (options, error));
  EXPECT_EQ (error, "an uneven density needs resampled inputs");
  options.resample = max_evaluation_samples + 1;
  EXPECT_FALSE (checkPerturbation (options, error));
  EXPECT_NE (error.find ("beyond the 1000000"), std::string::npos) << error;
}

TEST_F (EvaluationTest, UnperturbedInputsAreTheVerticesAndTheRows)
{
  // The defaults give the methods the vertices and measure at the rows, as the benchmark's
  // protocol says: the errors are those of the maps at the rows, by hand.
  DatasetShape r8, r9;
  std::string error;
  ASSERT_TRUE (loadDatasetShape (remeshed_, 8, r8, error)) << error;
  ASSERT_TRUE (loadDatasetShape (remeshed_, 9, r9, error)) << error;
  EvaluationOptions options;
  options.motion_seed = 5;  // a seed alone perturbs nothing
  EvaluationInput input;
  ASSERT_TRUE (makeEvaluationInput (r8, 8, options, input, error)) << error;
  for (std::size_t v = 0; v < r8.vertices.size (); ++v)
    ASSERT_EQ (input.points[v].getVector3fMap (), r8.vertices[v].getVector3fMap ());
  EXPECT_EQ (input.measured, r8.rows);
  EXPECT_EQ (input.measured_rows.back (), int (r8.rows.size ()) - 1);
  EXPECT_EQ (input.rotation, Eigen::Matrix3f::Identity ());

  // FPFH, whose map of the symmetric ellipsoids is far from exact.
  options.methods = {DescriptorMethod::FPFH};
  options.descriptors.normal_radius = 0.1;
  const EvaluationResult result = evaluate (remeshed_, options);
  Eigen::MatrixXf source, target;
  for (const auto& [shape, rows] : {std::pair (&r8, &source), std::pair (&r9, &target)})
    ASSERT_TRUE (describePoints (DescriptorMethod::FPFH, std::make_shared<Cloud> (shape->vertices),
                                 std::sqrt (surfaceArea (shape->vertices, shape->triangles)), options.descriptors,
                                 *rows, error));
  std::vector<int> map;
  nearestRows (source, target, map);
  GeodesicError measure;
  ASSERT_TRUE (measure.compute (r9.vertices, r9.triangles, r9.rows, error)) << error;
  std::vector<float> errors;
  ASSERT_TRUE (pairErrors (measure, map, r8.rows, r9.rows, errors, error)) << error;
  EXPECT_GT (meanError (errors), 0.05);
  EXPECT_EQ (result.variants[0].pair_means[0], meanError (errors));
  EXPECT_EQ (result.variants[0].pair_medians[0], medianError (errors));
}

TEST_F (EvaluationTest, RotationsAreProperAndYawKeepsTheUpAxis)
{
  DatasetShape shape;
  std::string error;
  ASSERT_TRUE (loadDatasetShape (poses_, 8, shape, error)) << error;
  const Eigen::Vector3f centroid = meanPoint (shape.vertices);
  EvaluationOptions options;
  for (InputRotation rotation : {InputRotation::YAW, InputRotation::SO3}) {
    options.rotation = rotation;
    std::vector<Eigen::Matrix3f> seen;
    for (std::size_t index = 0; index < 10; ++index) {
      EvaluationInput input;
      ASSERT_TRUE (makeEvaluationInput (shape, index, options, input, error)) << error;
      const Eigen::Matrix3f& r = input.rotation;
      EXPECT_NEAR (r.determinant (), 1.0f, 1e-5f);
      EXPECT_TRUE ((r.transpose () * r).isApprox (Eigen::Matrix3f::Identity (), 1e-5f));
      if (rotation == InputRotation::YAW)
        EXPECT_TRUE ((r * Eigen::Vector3f::UnitY ()).isApprox (Eigen::Vector3f::UnitY (), 1e-6f)) << index;
      for (std::size_t v = 0; v < shape.vertices.size (); ++v)
        ASSERT_TRUE (input.points[v].getVector3fMap ().isApprox (
            r * shape.vertices[v].getVector3fMap () + input.translation, 1e-5f));
      // The centroid moves by at most twice the RMS radius (the ellipsoid's is under 1).
      EXPECT_LT ((r * centroid + input.translation - centroid).norm (), 2.0f);
      for (const Eigen::Matrix3f& other : seen)
        EXPECT_FALSE (other.isApprox (r, 1e-3f)) << index;  // every shape its own rotation
      seen.push_back (r);
    }
  }
}

TEST_F (EvaluationTest, MotionKeepsFpfhAndShotButNotTheTrivialMap)
{
  // FPFH and SHOT are invariant to rigid motions; centred coordinates are not. On 642
  // vertices with bumps of three sizes, so that the descriptors have something to tell apart.
  Cloud sphere;
  Triangles triangles;
  test::icosphere (3, sphere, triangles);
  for (pcl::PointXYZ& point : sphere) {
    const Eigen::Vector3f p = point.getVector3fMap ();
    const float bumps = 0.5f * std::exp (-6.0f * (p - Eigen::Vector3f (1, 0, 0)).squaredNorm ()) +
                        0.3f * std::exp (-10.0f * (p - Eigen::Vector3f (0, 0.8f, 0.6f)).squaredNorm ()) +
                        0.2f * std::exp (-20.0f * (p - Eigen::Vector3f (0, -0.6f, -0.8f)).squaredNorm ());
    point.getVector3fMap () = (1.0f + bumps) * p;
  }
  DatasetDescription poses;
  std::string error;
  ASSERT_TRUE (describeDatasetFolder (test::writePoses (directory_.path () + "/fine", sphere, triangles).string (),
                                      poses, error))
      << error;
  EvaluationOptions options;
  options.methods = {DescriptorMethod::TRIVIAL, DescriptorMethod::FPFH, DescriptorMethod::SHOT};
  options.threads = options.descriptors.threads = 2;
  options.descriptors.normal_radius = 0.08;  // the default finds too few of these vertices
  const EvaluationResult still = evaluate (poses, options);
  options.rotation = InputRotation::SO3;
  const EvaluationResult moved = evaluate (poses, options);
  EXPECT_EQ (still.variants[0].mean, 0.0);
  EXPECT_GT (moved.variants[0].mean, 0.1);
  // The two test shapes are one shape a shift apart: FPFH is exact, turned or not (measured
  // 0 and 0); SHOT's frames, whose signs are ambiguous on a smooth surface, are near (0.042
  // and 0.034).
  EXPECT_EQ (still.variants[1].mean, 0.0);
  EXPECT_LT (moved.variants[1].mean, 0.005);
  EXPECT_LT (still.variants[2].mean, 0.06);
  EXPECT_NEAR (moved.variants[2].mean, still.variants[2].mean, 0.015);
}

TEST_F (EvaluationTest, MotionsAreSeededPerShapeWhateverThePairs)
{
  EvaluationOptions options;
  options.methods = {DescriptorMethod::TRIVIAL};
  options.rotation = InputRotation::YAW;
  options.resample = 200;
  options.motion_seed = 7;
  const auto pairs = [&] (std::size_t limit) {
    EvaluationPlan plan;
    EvaluationResult result;
    std::string error;
    EXPECT_TRUE (planEvaluation (poses_, options.task, true, limit, plan, error)) << error;
    EXPECT_TRUE (evaluateMatches (poses_, plan, options, result, error)) << error;
    std::map<Pairs::value_type, double> means;
    for (std::size_t j = 0; j < plan.pairs.size (); ++j)
      means[{plan.shapes[plan.pairs[j].source], plan.shapes[plan.pairs[j].target]}] = result.variants[0].pair_means[j];
    return means;
  };
  // Three of the training split's pairs, then all 56 of them on two threads: the three agree.
  const auto few = pairs (3);
  options.threads = 2;
  const auto all = pairs (0);
  ASSERT_EQ (few.size (), 3u);
  for (const auto& [pair, mean] : few)
    EXPECT_EQ (all.at (pair), mean) << pair.first << " -> " << pair.second;
  EXPECT_EQ (pairs (3), few);
  options.motion_seed = 8;
  EXPECT_NE (pairs (3), few);
}

TEST_F (EvaluationTest, ResampledInputsCarryTheTruthOfTheirVertices)
{
  DatasetShape shape;
  std::string error;
  ASSERT_TRUE (loadDatasetShape (poses_, 8, shape, error)) << error;
  EvaluationOptions options;
  options.resample = 1000;
  options.rotation = InputRotation::SO3;
  EvaluationInput input;
  ASSERT_TRUE (makeEvaluationInput (shape, 8, options, input, error)) << error;
  ASSERT_EQ (input.points.size (), 1000u);
  EXPECT_EQ (input.measured.size (), 1000u);
  EXPECT_EQ (input.measured_rows, input.vertex);  // one vertex order: a vertex's row is itself
  // Unmoved, a sample is near its vertex: within an edge of the 162-vertex ellipsoid.
  const Eigen::Matrix3f back = input.rotation.transpose ();
  for (std::size_t s = 0; s < 1000; ++s)
    ASSERT_LT ((back * (input.points[s].getVector3fMap () - input.translation) -
                shape.vertices[input.vertex[s]].getVector3fMap ())
                   .norm (),
               0.3f);

  // Each sample matched to itself: no error, every sample measured.
  GeodesicError measure;
  ASSERT_TRUE (measure.compute (shape.vertices, shape.triangles, shape.rows, error)) << error;
  std::vector<int> truth;
  for (int row : input.measured_rows)
    truth.push_back (shape.rows[row]);
  std::vector<float> errors;
  ASSERT_TRUE (pairErrors (measure, input.vertex, input.measured, truth, errors, error)) << error;
  EXPECT_EQ (errors, std::vector<float> (1000, 0.0f));

  // Between the two test shapes (a shift apart), the trivial map of samples is near, not exact.
  options.rotation = InputRotation::NONE;
  options.methods = {DescriptorMethod::TRIVIAL};
  const EvaluationResult result = evaluate (poses_, options);
  EXPECT_GT (result.variants[0].mean, 0.0);
  EXPECT_LT (result.variants[0].mean, 0.05);
}

TEST_F (EvaluationTest, UnevenSamplesCrowdOneSide)
{
  // A density that grows along a direction pulls the samples' centroid that way (on a unit
  // sphere, by 0.35 for the 10x law; test_surface_sampling measures the law itself).
  DatasetShape shape;
  std::string error;
  ASSERT_TRUE (loadDatasetShape (poses_, 8, shape, error)) << error;
  const Eigen::Vector3f mesh = meanPoint (shape.vertices);
  EvaluationOptions options;
  options.resample = 4000;
  const auto shift = [&] (bool uneven) {
    options.density.uneven = uneven;
    EvaluationInput input;
    EXPECT_TRUE (makeEvaluationInput (shape, 8, options, input, error)) << error;
    return (meanPoint (input.points) - mesh).norm ();
  };
  EXPECT_LT (shift (false), 0.03f);
  EXPECT_GT (shift (true), 0.15f);
}

TEST_F (EvaluationTest, SymmetryOfResampledAndMovedInputs)
{
  // The mirror image of the samples: the trivial symmetry of the ellipsoid is near, not exact;
  // refined on the samples' cloud Laplacian. Moved, only the mesh Laplacian is needed. Every
  // vertex has a row, so that every sample's vertex has its own truth.
  DatasetDescription dataset;
  std::string error;
  ASSERT_TRUE (describeDatasetFolder (
      test::writeRemeshed (directory_.path (), sphere_, triangles_, 1.0f, true).string (), dataset, error))
      << error;
  EvaluationOptions options;
  options.task = EvaluationTask::SYMMETRY;
  options.methods = {DescriptorMethod::TRIVIAL};
  options.resample = 500;
  options.zoomout = true;
  options.zoomout_options.k_start = 6;
  options.zoomout_options.k_end = 16;
  std::vector<std::string> stages;
  const auto run = [&] {
    EvaluationPlan plan;
    EvaluationResult result;
    stages.clear ();
    EXPECT_TRUE (planEvaluation (dataset, options.task, false, 0, plan, error)) << error;
    EXPECT_TRUE (evaluateMatches (dataset, plan, options, result, error,
                                  [&] (const std::string& stage, std::size_t done, std::size_t) {
                                    if (done == 0)
                                      stages.push_back (stage);
                                  }))
        << error;
    return result;
  };
  const EvaluationResult resampled = run ();
  EXPECT_EQ (stages[1], "cloud Laplacian bases");
  ASSERT_EQ (resampled.variants.size (), 2u);
  for (const EvaluationVariant& variant : resampled.variants) {
    EXPECT_GT (variant.mean, 0.0) << variant.name;
    EXPECT_LT (variant.mean, 0.05) << variant.name;
  }
  options.resample = 0;
  options.rotation = InputRotation::YAW;
  const EvaluationResult moved = run ();
  EXPECT_EQ (stages[1], "mesh Laplacian bases");
  EXPECT_GT (moved.variants[0].mean, 0.0);  // the mirror is along x, which the turn has moved

  // Uneven without resampling is refused before any work.
  options.density.uneven = true;
  EvaluationResult result;
  EXPECT_FALSE (evaluateMatches (dataset, {{0}, {{0, 0}}}, options, result, error));
  EXPECT_EQ (error, "an uneven density needs resampled inputs");
}
