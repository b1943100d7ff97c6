#include "common/byte_stream.h"
#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/training/checkpoint.h>
#include <pcl/symmatch/training/trainer.h>

#include "support/fifo.h"
#include "support/temporary_directory.h"
#include "support/thread_sum.h"
#include "support/training_shapes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numeric>
#include <thread>

using namespace pcl::symmatch;

namespace {

class TrainerTest : public ::testing::Test
{
protected:
  TrainerTest () : figure_ (FigureProportions (), 400, 5)
  {
    options_.pairs = 2;
    options_.points = 128;
    options_.learning_rate = 1e-3;
    options_.seed = 7;
    options_.threads = 2;
  }

  std::vector<TrainingShape>
  shapes (bool with_symmetry = true) const
  {
    std::vector<TrainingShape> result;
    for (std::uint64_t pose = 1; pose <= 4; ++pose)
      result.push_back (test::figureShape (figure_, pose, with_symmetry));
    return result;
  }

  /** \brief A trainer on the shapes, stepped `steps` times. */
  std::unique_ptr<Trainer>
  trained (int steps, const TrainerOptions& options) const
  {
    auto trainer = std::make_unique<Trainer> (options, test::smallNetwork (), InputNormalization ());
    std::string error;
    EXPECT_TRUE (trainer->setShapes (shapes (), error)) << error;
    LossValues values;
    for (int s = 0; s < steps; ++s)
      EXPECT_TRUE (trainer->step (values, error)) << error;
    return trainer;
  }

  SyntheticFigure figure_;
  TrainerOptions options_;
  test::TemporaryDirectory directory_{"test_trainer"};
};

}  // namespace

TEST_F (TrainerTest, ResumedRunEqualsTheUninterruptedRunBitForBit)
{
  for (Objective objective : {Objective::SUP, Objective::UNSUP}) {
    TrainerOptions options = options_;
    options.loss.objective = objective;
    options.loss.gamma = defaultGamma (objective);
    options.loss.comm_rows = 32;  // the unsupervised estimator draws rows: its stream must resume too
    const auto whole = trained (6, options);

    const auto first_half = trained (3, options);
    const std::string path = directory_.path () + "/run.checkpoint";
    std::string error;
    ASSERT_TRUE (saveCheckpoint (*first_half, path, error)) << error;
    Trainer resumed (options, test::smallNetwork (), InputNormalization ());
    ASSERT_TRUE (resumed.setShapes (shapes (), error)) << error;
    ASSERT_TRUE (loadCheckpoint (resumed, path, error)) << error;
    EXPECT_EQ (resumed.getIteration (), 3u);
    LossValues values;
    for (int s = 0; s < 3; ++s)
      ASSERT_TRUE (resumed.step (values, error)) << error;
    EXPECT_EQ (resumed.getModel ().getNetwork ().getParameters (), whole->getModel ().getNetwork ().getParameters ())
        << objectiveName (objective);
    EXPECT_EQ (resumed.serializeState (), whole->serializeState ()) << objectiveName (objective);
  }
}

TEST_F (TrainerTest, DataParallelRunTakesTheStepsOfOneProcess)
{
  for (Objective objective : {Objective::SUP, Objective::UNSUP}) {
    TrainerOptions options = options_;
    options.loss.objective = objective;
    options.loss.gamma = defaultGamma (objective);
    options.loss.comm_rows = 32;
    options.pairs = 3;  // split 1 + 2: the shares need not be equal
    options.threads = 1;
    Trainer single (options, test::smallNetwork (), InputNormalization ());
    std::string error;
    ASSERT_TRUE (single.setShapes (shapes (), error)) << error;
    LossValues single_values;
    ASSERT_TRUE (single.step (single_values, error)) << error;
    const double single_losses[1] = {single_values.total};
    double losses[2] = {0, 0};

    test::ThreadSum<float> sum (2);
    std::vector<std::unique_ptr<Trainer>> ranks;
    for (int rank = 0; rank < 2; ++rank) {
      ranks.push_back (std::make_unique<Trainer> (options, test::smallNetwork (), InputNormalization ()));
      ASSERT_TRUE (ranks.back ()->setShapes (shapes (), error)) << error;
      ASSERT_TRUE (ranks.back ()->setDataParallel (
          rank, 2, [&sum, rank] (float* values, std::size_t count) { sum.sum (rank, values, count); }, error))
          << error;
    }
    std::vector<std::thread> threads;
    for (int rank = 0; rank < 2; ++rank)
      threads.emplace_back ([&, rank] {
        LossValues values;
        std::string step_error;
        for (int s = 0; s < 4; ++s) {
          EXPECT_TRUE (ranks[rank]->step (values, step_error)) << step_error;
          if (s == 0)
            losses[rank] = values.total;
        }
      });
    for (std::thread& thread : threads)
      thread.join ();
    // Both processes hold the same model and report the losses of the whole batch. (The
    // parameters themselves drift from the one-process run's: Adam's first steps move each
    // by about +-lr whatever the gradient's size, so rounding-level differences in tiny
    // gradients show up at lr scale. test_training_step compares the gradients.)
    EXPECT_EQ (ranks[0]->getModel ().getNetwork ().getParameters (),
               ranks[1]->getModel ().getNetwork ().getParameters ())
        << objectiveName (objective);
    EXPECT_EQ (ranks[0]->getModel ().getNetwork ().getBuffers (), ranks[1]->getModel ().getNetwork ().getBuffers ());
    EXPECT_NEAR (losses[0], single_losses[0], 1e-4 * single_losses[0]) << objectiveName (objective);
    EXPECT_EQ (losses[0], losses[1]);
  }
  std::string error;
  Trainer trainer (options_, test::smallNetwork (), InputNormalization ());
  EXPECT_FALSE (trainer.setDataParallel (0, 3, {}, error));  // 2 pairs for 3 processes
  EXPECT_FALSE (trainer.setDataParallel (2, 2, {}, error));
}

TEST_F (TrainerTest, TheLossFallsAndTheBestModelIsKept)
{
  Trainer trainer (options_, test::smallNetwork (), InputNormalization ());
  std::string error;
  ASSERT_TRUE (trainer.setShapes (shapes (), error)) << error;
  double early = 0.0, late = 0.0;
  LossValues values;
  for (int s = 0; s < 120; ++s) {
    ASSERT_TRUE (trainer.step (values, error)) << error;
    if (s < 10)
      early += values.total;
    if (s >= 110)
      late += values.total;
    if (s == 59)
      EXPECT_TRUE (trainer.recordValidation (0.5));
  }
  EXPECT_LT (late, 0.6 * early) << "first 10: " << early / 10 << ", last 10: " << late / 10;
  EXPECT_FALSE (trainer.recordValidation (0.7));
  EXPECT_EQ (trainer.getBestIteration (), 60u);
  EXPECT_EQ (trainer.getBestError (), 0.5);
  // The kept model is the one of iteration 60, not the current one.
  EXPECT_NE (trainer.getBestModel ()->getNetwork ().getParameters (),
             trainer.getModel ().getNetwork ().getParameters ());
}

TEST_F (TrainerTest, CheckpointsOfOtherRunsAndDamagedFilesAreRefused)
{
  const auto trainer = trained (2, options_);
  const std::string path = directory_.path () + "/run.checkpoint";
  std::string error;
  ASSERT_TRUE (saveCheckpoint (*trainer, path, error)) << error;
  EXPECT_FALSE (directory_.hasTemporaryFiles ());

  TrainerOptions other = options_;
  other.learning_rate = 2e-3;
  Trainer different_options (other, test::smallNetwork (), InputNormalization ());
  ASSERT_TRUE (different_options.setShapes (shapes (), error));
  EXPECT_FALSE (loadCheckpoint (different_options, path, error));
  EXPECT_NE (error.find ("other options"), std::string::npos) << error;

  Trainer different_shapes (options_, test::smallNetwork (), InputNormalization ());
  std::vector<TrainingShape> moved = shapes ();
  moved[1].vertices[0].x += 0.01f;
  ASSERT_TRUE (different_shapes.setShapes (moved, error));
  EXPECT_FALSE (loadCheckpoint (different_shapes, path, error));
  EXPECT_NE (error.find ("other shapes"), std::string::npos) << error;

  PointNetConfig wider = test::smallNetwork ();
  wider.head_widths = {48};
  Trainer different_network (options_, wider, InputNormalization ());
  ASSERT_TRUE (different_network.setShapes (shapes (), error));
  EXPECT_FALSE (loadCheckpoint (different_network, path, error));
  EXPECT_NE (error.find ("network differs"), std::string::npos) << error;

  Trainer fresh (options_, test::smallNetwork (), InputNormalization ());
  ASSERT_TRUE (fresh.setShapes (shapes (), error));
  const std::string before = fresh.serializeState ();
  std::string bytes;
  {
    std::ifstream in (path, std::ios::binary);
    bytes.assign (std::istreambuf_iterator<char> (in), {});
  }
  for (std::size_t at : {std::size_t (3), bytes.size () / 2, bytes.size () - 1}) {
    std::string damaged = bytes;
    damaged[at] ^= 0x04;
    std::ofstream (path, std::ios::binary) << damaged;
    EXPECT_FALSE (loadCheckpoint (fresh, path, error));
    EXPECT_NE (error.find ("checksum"), std::string::npos) << error;
  }
  std::ofstream (path, std::ios::binary) << bytes.substr (0, bytes.size () / 3);
  EXPECT_FALSE (loadCheckpoint (fresh, path, error));
  std::ofstream (path, std::ios::binary) << "xy";
  EXPECT_FALSE (loadCheckpoint (fresh, path, error));
  EXPECT_NE (error.find ("not a checkpoint"), std::string::npos) << error;
  EXPECT_FALSE (loadCheckpoint (fresh, directory_.path () + "/missing", error));
  EXPECT_NE (error.find ("cannot open"), std::string::npos) << error;
  EXPECT_FALSE (loadCheckpoint (fresh, directory_.path (), error));
  EXPECT_NE (error.find ("not a regular file"), std::string::npos) << error;
  const std::string fifo = directory_.path () + "/run.fifo";
  ASSERT_TRUE (test::makeFifo (fifo));
  bool loaded = true;
  EXPECT_TRUE (test::returnsWithoutAWriter (fifo, [&] { loaded = loadCheckpoint (fresh, fifo, error); }));
  EXPECT_FALSE (loaded);
  EXPECT_NE (error.find ("not a regular file"), std::string::npos) << error;
  // None of the refusals touched the trainer.
  EXPECT_EQ (fresh.serializeState (), before);
}

TEST_F (TrainerTest, CosineScheduleFallsFromTheLearningRateToZeroAndStops)
{
  TrainerOptions options = options_;
  options.cosine_iterations = 4;
  Trainer trainer (options, test::smallNetwork (), InputNormalization ());
  std::string error;
  ASSERT_TRUE (trainer.setShapes (shapes (), error)) << error;
  const double expected[] = {1e-3, 1e-3 * (1 + std::sqrt (0.5)) / 2, 0.5e-3, 1e-3 * (1 - std::sqrt (0.5)) / 2, 0.0};
  LossValues values;
  for (int t = 0; t < 4; ++t) {
    EXPECT_NEAR (trainer.getLearningRate (), expected[t], 1e-15) << "iteration " << t;
    ASSERT_TRUE (trainer.step (values, error)) << error;
  }
  EXPECT_EQ (trainer.getLearningRate (), 0.0);
  // Past the schedule's end the parameters stay where it left them.
  const std::vector<float> at_end = trainer.getModel ().getNetwork ().getParameters ();
  ASSERT_TRUE (trainer.step (values, error)) << error;
  EXPECT_EQ (trainer.getModel ().getNetwork ().getParameters (), at_end);

  // The first step is the constant schedule's; the second, at a smaller rate, is not.
  EXPECT_EQ (trained (1, options)->getModel ().getNetwork ().getParameters (),
             trained (1, options_)->getModel ().getNetwork ().getParameters ());
  EXPECT_NE (trained (2, options)->getModel ().getNetwork ().getParameters (),
             trained (2, options_)->getModel ().getNetwork ().getParameters ());
  EXPECT_EQ (Trainer (options_, test::smallNetwork (), InputNormalization ()).getLearningRate (), 1e-3);
  // A checkpoint of one schedule does not resume another.
  EXPECT_NE (options.describe (), options_.describe ());
}

TEST_F (TrainerTest, StatesWithDamagedOptimiserMomentsAreRefused)
{
  const auto trainer = trained (1, options_);
  const std::string bytes = trainer->serializeState ();
  // Walk the state to Adam's second moment: magic, version, options, shapes key, iteration,
  // model, optimiser step, first moment.
  std::string error, text;
  std::uint32_t word;
  std::uint64_t wide;
  std::vector<float> values;
  ByteReader reader (bytes, error);
  ASSERT_TRUE (reader.skip (8, "magic") && reader.u32 (word, "version") && reader.string (text, "options") &&
               reader.u32 (word, "key") && reader.u64 (wide, "iteration") && reader.string (text, "model") &&
               reader.u64 (wide, "step") && reader.floats (values, "first"));
  const std::size_t second = reader.position () + 8;
  for (float bad : {-1.0f, std::numeric_limits<float>::quiet_NaN (), std::numeric_limits<float>::infinity ()}) {
    std::string damaged = bytes;
    ByteWriter writer;
    writer.f32 (bad);
    damaged.replace (second, 4, writer.bytes ());
    Trainer fresh (options_, test::smallNetwork (), InputNormalization ());
    ASSERT_TRUE (fresh.setShapes (shapes (), error)) << error;
    const std::string before = fresh.serializeState ();
    EXPECT_FALSE (fresh.deserializeState (damaged, error)) << bad;
    EXPECT_NE (error.find ("optimiser state is damaged"), std::string::npos) << error;
    EXPECT_EQ (fresh.serializeState (), before);
    EXPECT_TRUE (fresh.deserializeState (bytes, error)) << error;
  }
}

TEST_F (TrainerTest, ObjectivesThatNeedSymmetryRefuseShapesWithoutIt)
{
  std::string error;
  Trainer supervised (options_, test::smallNetwork (), InputNormalization ());
  EXPECT_FALSE (supervised.setShapes (shapes (false), error));
  EXPECT_NE (error.find ("needs symmetry"), std::string::npos) << error;
  TrainerOptions options = options_;
  options.loss.objective = Objective::UNSUP;
  Trainer unsupervised (options, test::smallNetwork (), InputNormalization ());
  EXPECT_TRUE (unsupervised.setShapes (shapes (false), error)) << error;
  options.augmentation.mirror = 0.5;
  Trainer mirroring (options, test::smallNetwork (), InputNormalization ());
  EXPECT_FALSE (mirroring.setShapes (shapes (false), error));
  EXPECT_NE (error.find ("mirror augmentation needs symmetry"), std::string::npos) << error;
  // Partial clouds are cut from surfaces: the figures are clouds without triangles.
  options.augmentation.mirror = 0;
  options.augmentation.partial = 0.5;
  Trainer partial (options, test::smallNetwork (), InputNormalization ());
  EXPECT_FALSE (partial.setShapes (shapes (false), error));
  EXPECT_NE (error.find ("has no triangles"), std::string::npos) << error;
  EXPECT_FALSE (unsupervised.setShapes ({test::figureShape (figure_, 1, false)}, error));
  EXPECT_NE (error.find ("at least 2 shapes"), std::string::npos) << error;
  LossValues values;
  Trainer empty (options, test::smallNetwork (), InputNormalization ());
  EXPECT_FALSE (empty.step (values, error));
}

TEST_F (TrainerTest, TheMirrorNearestTruthUsesNoSymmetryGroundTruth)
{
  TrainerOptions options = options_;
  options.loss.objective = Objective::UNSUP;
  options.loss.gamma = defaultGamma (Objective::UNSUP);
  options.loss.comm_rows = 32;
  options.augmentation.mirror = 0.5;
  options.augmentation.mirror_truth = MirrorTruth::NEAREST;
  std::string error;
  ASSERT_TRUE (options.check (error)) << error;
  EXPECT_NE (options.describe ().find ("mirror_truth nearest"), std::string::npos) << options.describe ();
  EXPECT_EQ (options_.describe ().find ("mirror_truth"), std::string::npos) << options_.describe ();
  // Shapes with and without symmetry ground truth train alike: it is not read.
  Trainer with_truth (options, test::smallNetwork (), InputNormalization ());
  Trainer without_truth (options, test::smallNetwork (), InputNormalization ());
  ASSERT_TRUE (with_truth.setShapes (shapes (true), error)) << error;
  ASSERT_TRUE (without_truth.setShapes (shapes (false), error)) << error;
  LossValues values;
  for (int s = 0; s < 3; ++s) {
    ASSERT_TRUE (with_truth.step (values, error)) << error;
    ASSERT_TRUE (without_truth.step (values, error)) << error;
  }
  EXPECT_EQ (with_truth.serializeState (), without_truth.serializeState ());
  // It stands in for the truth of mirrored clouds only, and only where there are some.
  for (Objective objective : {Objective::SUP, Objective::NN_NNSYM}) {
    TrainerOptions supervised = options;
    supervised.loss.objective = objective;
    EXPECT_FALSE (supervised.check (error));
    EXPECT_NE (error.find ("needs the ground truth itself"), std::string::npos) << error;
  }
  options.augmentation.mirror = 0;
  EXPECT_FALSE (options.check (error));
  EXPECT_NE (error.find ("mirror probability is 0"), std::string::npos) << error;
}

TEST_F (TrainerTest, AnInitialModelIsWhereTheRunStarts)
{
  const auto donor = trained (3, options_);
  const PointNet<float>& trained_network = donor->getModel ().getNetwork ();
  Trainer fine (options_, test::smallNetwork (), InputNormalization ());
  std::string error;
  ASSERT_TRUE (fine.setShapes (shapes (), error)) << error;
  ASSERT_NE (fine.getModel ().getNetwork ().getParameters (), trained_network.getParameters ());
  ASSERT_TRUE (fine.setInitialModel (donor->getModel (), error)) << error;
  EXPECT_EQ (fine.getModel ().getNetwork ().getParameters (), trained_network.getParameters ());
  EXPECT_EQ (fine.getModel ().getNetwork ().getBuffers (), trained_network.getBuffers ());
  LossValues values;
  ASSERT_TRUE (fine.step (values, error)) << error;
  EXPECT_FALSE (fine.setInitialModel (donor->getModel (), error));
  EXPECT_NE (error.find ("before the first iteration"), std::string::npos) << error;

  PointNetConfig other = test::smallNetwork ();
  other.embedding_size = 4;
  Trainer narrow (options_, other, InputNormalization ());
  const std::vector<float> before = narrow.getModel ().getNetwork ().getParameters ();
  EXPECT_FALSE (narrow.setInitialModel (donor->getModel (), error));
  EXPECT_NE (error.find ("embedding size 8"), std::string::npos) << error;
  EXPECT_EQ (narrow.getModel ().getNetwork ().getParameters (), before);
  // A run with local support grows it from a model without; another radius is refused.
  PointNetConfig local = test::smallNetwork ();
  local.local_radius = 0.5f;
  Trainer grown (options_, local, InputNormalization ());
  ASSERT_TRUE (grown.setInitialModel (donor->getModel (), error)) << error;
  const std::vector<float>& grown_parameters = grown.getModel ().getNetwork ().getParameters ();
  ASSERT_EQ (grown_parameters.size (), trained_network.getParameters ().size () + 3 * local.point_widths.front ());
  EXPECT_TRUE (std::equal (trained_network.getParameters ().begin (), trained_network.getParameters ().end (),
                           grown_parameters.begin ()));
  EXPECT_EQ (grown.getModel ().getNetwork ().getBuffers (), trained_network.getBuffers ());
  local.local_radius = 0.25f;
  Trainer other_radius (options_, local, InputNormalization ());
  EXPECT_FALSE (other_radius.setInitialModel (grown.getModel (), error));
  EXPECT_NE (error.find ("local radius 0.5"), std::string::npos) << error;
  InputNormalization scaled;
  scaled.target_rms = 0.5f;
  Trainer rescaled (options_, test::smallNetwork (), scaled);
  EXPECT_FALSE (rescaled.setInitialModel (donor->getModel (), error));
  EXPECT_NE (error.find ("normalises its input"), std::string::npos) << error;
}

TEST (TrainerOptions, BadValuesAreRefused)
{
  std::string error;
  EXPECT_TRUE (TrainerOptions ().check (error)) << error;
  TrainerOptions options;
  options.pairs = 0;
  EXPECT_FALSE (options.check (error));
  options = TrainerOptions ();
  options.learning_rate = -1;
  EXPECT_FALSE (options.check (error));
  options = TrainerOptions ();
  options.loss.tau = 0;
  EXPECT_FALSE (options.check (error));
  options = TrainerOptions ();
  options.augmentation.outliers = 1.5;
  EXPECT_FALSE (options.check (error));
  options = TrainerOptions ();
  options.loss.turn_margin = std::nan ("");
  EXPECT_FALSE (options.check (error));
  options.loss.turn_margin = 0.2;
  options.loss.turn_weight = -1;
  EXPECT_FALSE (options.check (error));
  // A run without the turn loss keeps the description (and checkpoints) it had before it existed.
  EXPECT_EQ (TrainerOptions ().describe ().find ("turn"), std::string::npos);
  options.loss.turn_weight = 1;
  EXPECT_NE (options.describe ().find (", turn 1, turn_margin 0.2, "), std::string::npos);
  // The description names what decides the result.
  EXPECT_NE (TrainerOptions ().describe ().find ("objective sup"), std::string::npos);
  EXPECT_NE (TrainerOptions ().describe ().find ("lr 0.0001, "), std::string::npos);
  EXPECT_NE (TrainerOptions ().describe ().find ("tau 0.3, "), std::string::npos);
}

TEST_F (TrainerTest, APrincipalFrameRunKeepsTheReferenceOfItsCurrentNetwork)
{
  InputNormalization normalization;
  normalization.mode = InputNormalization::Mode::PRINCIPAL_FRAME;
  Trainer trainer (options_, test::smallNetwork (), normalization);
  std::string error;
  ASSERT_TRUE (trainer.setShapes (shapes (), error)) << error;
  // All 400 points of each of the 4 shapes (fewer than reference_shapes and reference_points).
  const Eigen::MatrixXf first = trainer.getModel ().getReference ();
  ASSERT_EQ (first.rows (), 4 * 400);
  ASSERT_EQ (first.cols (), trainer.getModel ().getEmbeddingSize ());
  // The same points in the other 7 turns: what the choice of a frame weighs it against.
  const Eigen::MatrixXf first_turned = trainer.getModel ().getTurnedReference ();
  ASSERT_EQ (first_turned.rows (), 7 * 4 * 400);
  EXPECT_EQ (trainer.getModel ().frameVote (first), 0.0f);
  LossValues values;
  ASSERT_TRUE (trainer.step (values, error)) << error;
  EXPECT_FALSE (trainer.getModel ().getReference ().isApprox (first));
  EXPECT_FALSE (trainer.getModel ().getTurnedReference ().isApprox (first_turned));
  // The model embeds a turned cloud as it is, and saves and loads with its reference.
  Eigen::MatrixXf embedding;
  const Eigen::MatrixXf cloud = figure_.computePoints (FigurePose::randomPose (9));
  EXPECT_TRUE (trainer.getModel ().embed (cloud, embedding, 2));
  EXPECT_NE (nullptr, deserializeModel (serializeModel (trainer.getModel ()), error)) << error;

  TrainerOptions rotating = options_;
  rotating.augmentation.rotation = 1.0;
  Trainer refused (rotating, test::smallNetwork (), normalization);
  EXPECT_FALSE (refused.setShapes (shapes (), error));
  EXPECT_NE (std::string::npos, error.find ("rotation augmentation has no effect")) << error;

  // The turn loss: a principal-frame run takes it, one in the clouds' own axes refuses it.
  TrainerOptions turning = options_;
  turning.loss.turn_weight = 1.0;
  Trainer turned (turning, test::smallNetwork (), normalization);
  ASSERT_TRUE (turned.setShapes (shapes (), error)) << error;
  ASSERT_TRUE (turned.step (values, error)) << error;
  EXPECT_GT (values.turn, 0.0);
  Trainer own_axes (turning, test::smallNetwork (), InputNormalization ());
  EXPECT_FALSE (own_axes.setShapes (shapes (), error));
  EXPECT_NE (std::string::npos, error.find ("-frame principal")) << error;
}

TEST_F (TrainerTest, ShapesAreOrientedLikeTheFirst)
{
  std::vector<TrainingShape> list = shapes (), turned = shapes ();
  const Eigen::Matrix3d turn = Eigen::AngleAxisd (2.5, Eigen::Vector3d (1, -2, 0.5).normalized ()).toRotationMatrix ();
  for (auto& point : turned[2].vertices)
    point.getVector3fMap () = (turn * point.getVector3fMap ().cast<double> ()).cast<float> ();
  orientTrainingShapes (list);
  orientTrainingShapes (turned);
  EXPECT_EQ (list[0].orientation, Eigen::Matrix3d::Identity ());
  // Another pose stands nearly as the first; a turned copy of it is turned back as well.
  EXPECT_LT (Eigen::AngleAxisd (list[2].orientation).angle (), 0.6);
  EXPECT_LT ((turned[2].orientation * turn - list[2].orientation).norm (), 1e-6);
  EXPECT_NEAR (turned[2].orientation.determinant (), 1.0, 1e-9);
}

TEST_F (TrainerTest, PairsAreDrawnWithinADataset)
{
  // A second dataset of another resolution: its rows are not the first's, so a pair across
  // the two has no ground truth and makeTrainingPair refuses it.
  const SyntheticFigure coarse (FigureProportions (), 300, 5);
  std::vector<TrainingShape> list = shapes ();
  for (std::uint64_t pose = 5; pose <= 7; ++pose) {
    list.push_back (test::figureShape (coarse, pose, true));
    list.back ().dataset = 1;
  }
  Trainer trainer (options_, test::smallNetwork (), InputNormalization ());
  std::string error;
  ASSERT_TRUE (trainer.setShapes (list, error)) << error;
  LossValues values;
  for (int s = 0; s < 12; ++s)
    ASSERT_TRUE (trainer.step (values, error)) << "step " << s + 1 << ": " << error;

  // A dataset of one shape has no pair.
  list.resize (5);
  Trainer lone (options_, test::smallNetwork (), InputNormalization ());
  EXPECT_FALSE (lone.setShapes (list, error));
  EXPECT_NE (std::string::npos, error.find ("within a dataset")) << error;
}
