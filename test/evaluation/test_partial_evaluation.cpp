#include <pcl/symmatch/evaluation/evaluation.h>

#include "support/temporary_directory.h"
#include "support/test_datasets.h"

#include <gtest/gtest.h>

#include <cmath>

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

  /** \brief Plans and evaluates the test pairs; the result, or a failure. */
  EvaluationResult
  evaluate (const EvaluationOptions& options)
  {
    EvaluationPlan plan;
    EvaluationResult result;
    std::string error;
    EXPECT_TRUE (planEvaluation (poses_, options.task, false, 0, plan, error)) << error;
    EXPECT_TRUE (evaluateMatches (poses_, plan, options, result, error)) << error;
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
  EXPECT_FALSE (checkPerturbation (options, error));
  EXPECT_EQ (error, "partial shapes are evaluated for matching only");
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
