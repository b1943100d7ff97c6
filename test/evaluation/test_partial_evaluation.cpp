#include <pcl/symmatch/evaluation/evaluation.h>

#include "support/temporary_directory.h"
#include "support/test_datasets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>

using namespace pcl::symmatch;

namespace {

/** \brief The small dataset of shifted ellipsoids of test_datasets.h, described. */
class PartialEvaluationTest : public ::testing::Test
{
protected:
  void
  SetUp () override
  {
    ASSERT_FALSE (directory_.path ().empty ());
    test::Cloud sphere;
    test::Triangles triangles;
    test::icosphere (2, sphere, triangles);
    std::string error;
    ASSERT_TRUE (
        describeDatasetFolder (test::writePoses (directory_.path (), sphere, triangles).string (), poses_, error))
        << error;
  }

  /** \brief Plans and evaluates the test pairs (of dataset, by default the poses); the
   * result, or a failure.
   */
  EvaluationResult
  evaluate (const EvaluationOptions& options)
  {
    return evaluate (poses_, options);
  }
  static EvaluationResult
  evaluate (const DatasetDescription& dataset, const EvaluationOptions& options)
  {
    EvaluationPlan plan;
    EvaluationResult result;
    std::string error;
    EXPECT_TRUE (planEvaluation (dataset, options.task, false, 0, plan, error)) << error;
    EXPECT_TRUE (evaluateMatches (dataset, plan, options, result, error)) << error;
    return result;
  }

  test::TemporaryDirectory directory_{"test_partial_evaluation"};
  DatasetDescription poses_;
};

}  // namespace

TEST_F (PartialEvaluationTest, SourcesAreThePartTheirRegionKeeps)
{
  DatasetShape shape;
  std::string error;
  ASSERT_TRUE (loadDatasetShape (poses_, 8, shape, error)) << error;
  const std::size_t n = shape.vertices.size ();
  EvaluationOptions options;
  options.partial = PartialKind::CUTS;
  EXPECT_EQ (perturbationLabel (options), " partial cuts");
  EvaluationInput whole, cut, again, other;
  // As a target the shape stays whole; as a source it is cut, the same way every time.
  ASSERT_TRUE (makeEvaluationInput (shape, 8, options, whole, error)) << error;
  ASSERT_TRUE (makeEvaluationInput (shape, 8, options, cut, error, true)) << error;
  ASSERT_TRUE (makeEvaluationInput (shape, 8, options, again, error, true)) << error;
  ASSERT_TRUE (makeEvaluationInput (shape, 9, options, other, error, true)) << error;
  EXPECT_EQ (whole.points.size (), n);
  EXPECT_GT (cut.points.size (), n * 4 / 10);
  EXPECT_LT (cut.points.size (), n);
  EXPECT_EQ (cut.vertex, again.vertex);
  EXPECT_NE (cut.vertex, other.vertex);
  // Each kept point is its own vertex, each measured point a kept one with that vertex's row.
  ASSERT_EQ (cut.measured.size (), cut.measured_rows.size ());
  EXPECT_GT (cut.measured.size (), 0u);
  for (std::size_t i = 0; i < cut.points.size (); ++i)
    ASSERT_EQ (cut.points[i].getVector3fMap (), shape.vertices[cut.vertex[i]].getVector3fMap ());
  for (std::size_t k = 0; k < cut.measured.size (); ++k)
    EXPECT_EQ (shape.rows[cut.measured_rows[k]], cut.vertex[cut.measured[k]]);

  // Resampled, turned and holed: the samples kept, moved after the cut.
  options.partial = PartialKind::HOLES;
  options.resample = 2000;
  options.rotation = InputRotation::SO3;
  EvaluationInput holed;
  ASSERT_TRUE (makeEvaluationInput (shape, 8, options, holed, error, true)) << error;
  EXPECT_LT (holed.points.size (), 2000u * 95 / 100);
  EXPECT_GT (holed.points.size (), 2000u * 5 / 10);
  EXPECT_EQ (holed.measured.size (), holed.points.size ());
  EXPECT_EQ (perturbationLabel (options), " so3 resample 2000 partial holes");

  options = EvaluationOptions ();
  options.partial = PartialKind::CUTS;
  options.task = EvaluationTask::SYMMETRY;
  EXPECT_TRUE (checkPerturbation (options, error)) << error;
  options.partial_targets = true;
  EXPECT_FALSE (checkPerturbation (options, error));
  EXPECT_EQ (error, "a symmetry map's target is its source's mirror image: it has no partial target of its own");
}

TEST_F (PartialEvaluationTest, PartialSourcesAreMatchedToWholeTargets)
{
  // Every method runs, its errors finite; FPFH's and the trivial map's errors grow with the
  // cut, as a part of a shape is a different cloud.
  EvaluationOptions options;
  options.methods = {DescriptorMethod::TRIVIAL, DescriptorMethod::FPFH};
  options.descriptors.normal_radius = 0.1;
  const EvaluationResult whole = evaluate (options);
  options.partial = PartialKind::TWO_CUTS;
  const EvaluationResult cut = evaluate (options);
  ASSERT_EQ (cut.variants.size (), 2u);
  for (std::size_t v = 0; v < 2; ++v) {
    EXPECT_TRUE (std::isfinite (cut.variants[v].mean)) << cut.variants[v].name;
    EXPECT_NE (cut.variants[v].mean, whole.variants[v].mean) << cut.variants[v].name;
  }
}

TEST_F (PartialEvaluationTest, ZoomOutRefinesPartialSourcesOnTheMeshTheyKeep)
{
  // Meshes with a seam, as FAUST-R's have: vertex 0 doubled, half its triangles on the copy.
  // A cloud Laplacian refuses the coincident points; the kept mesh's does not.
  test::Cloud sphere;
  test::Triangles triangles;
  test::icosphere (2, sphere, triangles);
  sphere.push_back (sphere[0]);
  bool half = false;
  for (Eigen::Vector3i& triangle : triangles)
    for (int c = 0; c < 3; ++c)
      if (triangle[c] == 0 && (half = !half))
        triangle[c] = int (sphere.size ()) - 1;
  test::TemporaryDirectory directory ("test_partial_zoomout");
  std::string error;
  ASSERT_TRUE (describeDatasetFolder (test::writePoses (directory.path (), sphere, triangles).string (), poses_, error))
      << error;
  EvaluationOptions options;
  options.methods = {DescriptorMethod::TRIVIAL};
  options.zoomout = true;
  options.zoomout_options.k_start = 4;
  options.zoomout_options.k_end = 12;
  options.zoomout_options.step = 4;
  // Partial sources to whole targets, then partial to partial, where targets keep a part too.
  for (const auto& [kind, partial_targets] :
       {std::make_pair (PartialKind::CUTS, false), {PartialKind::HOLES, false}, {PartialKind::CUTS, true}}) {
    options.partial = kind;
    options.partial_targets = partial_targets;
    const EvaluationResult result = evaluate (options);
    ASSERT_EQ (result.variants.size (), 2u) << partialKindName (kind);
    EXPECT_EQ (result.variants[1].name, "trivial+zo");
    EXPECT_TRUE (std::isfinite (result.variants[1].mean)) << partialKindName (kind);
  }
}

TEST_F (PartialEvaluationTest, PartialToPartialMeasuresWhereATrueMatchIsKept)
{
  EvaluationOptions options;
  options.methods = {DescriptorMethod::TRIVIAL};
  options.partial = PartialKind::CUTS;
  options.partial_targets = true;
  const EvaluationResult result = evaluate (options);
  ASSERT_EQ (result.variants.size (), 1u);
  ASSERT_FALSE (result.pairs.empty ());
  EXPECT_LE (result.pairs.size (), result.planned_pairs);
  ASSERT_EQ (result.overlaps.size (), result.pairs.size ());
  for (double overlap : result.overlaps) {
    EXPECT_GE (overlap, partial_min_overlap);
    EXPECT_LE (overlap, partial_max_overlap);
  }
  // The trivial map answers every point: its precision is the share of points with a true
  // match, its recall 1; its errors, of the points that have one, are those of a map.
  const EvaluationVariant& trivial = result.variants[0];
  const MatchAnswers& answers = trivial.answers;
  EXPECT_EQ (answers.unmatched_with_partner + answers.unmatched_without_partner, 0u);
  EXPECT_GT (answers.matched_without_partner, 0u);
  EXPECT_DOUBLE_EQ (answers.recall (), 1.0);
  EXPECT_LT (answers.precision (), partial_max_overlap + 1e-9);
  EXPECT_GT (answers.precision (), partial_min_overlap - 1e-9);
  EXPECT_TRUE (std::isfinite (trivial.mean));
  // The answers' columns are in the table.
  EXPECT_NE (evaluationTable (result, "poses").find ("| precision | recall |"), std::string::npos);

  // Partial targets are cut on their own meshes: another region than the source's.
  DatasetShape shape;
  std::string error;
  ASSERT_TRUE (loadDatasetShape (poses_, 8, shape, error)) << error;
  EvaluationInput as_source, as_target;
  ASSERT_TRUE (makeEvaluationInput (shape, 8, options, as_source, error, true)) << error;
  ASSERT_TRUE (makeEvaluationInput (shape, 8, options, as_target, error)) << error;
  EXPECT_LT (as_target.points.size (), shape.vertices.size ());
  EXPECT_NE (as_target.points.size (), as_source.points.size ());
}

TEST_F (PartialEvaluationTest, PartialTargetsNeedPartialSources)
{
  EvaluationOptions options;
  options.methods = {DescriptorMethod::TRIVIAL};
  options.partial_targets = true;
  std::string error;
  EXPECT_FALSE (checkPerturbation (options, error));
  EXPECT_EQ (error, "partial targets need partial sources (a partial kind)");
  options.partial = PartialKind::HOLES;
  options.learned_max_distance = -1.0f;
  EXPECT_FALSE (checkPerturbation (options, error));
  options.learned_max_distance = 0.5f;
  EXPECT_TRUE (checkPerturbation (options, error)) << error;
}

TEST_F (PartialEvaluationTest, SymmetryOfAPartialShapeIsMeasuredWhereThePartnerIsKept)
{
  test::Cloud sphere;
  test::Triangles triangles;
  test::icosphere (2, sphere, triangles);
  test::TemporaryDirectory directory ("test_partial_symmetry");
  DatasetDescription remeshed;
  std::string error;
  ASSERT_TRUE (describeDatasetFolder (test::writeRemeshed (directory.path (), sphere, triangles, 1.0f, true).string (),
                                      remeshed, error))
      << error;
  EvaluationOptions options;
  options.task = EvaluationTask::SYMMETRY;
  options.methods = {DescriptorMethod::TRIVIAL};
  const EvaluationResult whole = evaluate (remeshed, options);
  options.partial = PartialKind::CUTS;
  const EvaluationResult cut = evaluate (remeshed, options);
  ASSERT_EQ (cut.pairs.size (), whole.pairs.size ());
  // A cut keeps some points whose mirror partner it takes away: those have no true match.
  const MatchAnswers& answers = cut.variants[0].answers;
  EXPECT_GT (answers.matched_without_partner, 0u);
  EXPECT_GT (answers.matched_with_partner, 0u);
  EXPECT_DOUBLE_EQ (answers.recall (), 1.0);
  EXPECT_EQ (whole.variants[0].answers.matched_without_partner, 0u);
  for (double overlap : cut.overlaps)
    EXPECT_LT (overlap, 1.0);
  EXPECT_TRUE (std::isfinite (cut.variants[0].mean));
}
