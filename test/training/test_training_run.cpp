#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/training/checkpoint.h>
#include <pcl/symmatch/training/training_run.h>

#include "support/program_runner.h"
#include "support/temporary_directory.h"
#include "support/training_shapes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <memory>

using namespace pcl::symmatch;
namespace fs = std::filesystem;

namespace {

class TrainingRunTest : public ::testing::Test
{
protected:
  TrainingRunTest () : figure_ (FigureProportions (), 300, 5)
  {
    options_.pairs = 2;
    options_.points = 64;
    options_.learning_rate = 1e-3;
    options_.seed = 11;
    options_.threads = 1;
  }

  /** \brief A trainer on four posed figures. */
  std::unique_ptr<Trainer>
  makeTrainer () const
  {
    auto trainer = std::make_unique<Trainer> (options_, test::smallNetwork (), trainingNormalization ());
    std::vector<TrainingShape> shapes;
    for (std::uint64_t pose = 1; pose <= 4; ++pose)
      shapes.push_back (test::figureShape (figure_, pose, true));
    std::string error;
    EXPECT_TRUE (trainer->setShapes (std::move (shapes), error)) << error;
    return trainer;
  }

  /** \brief A run writing name.model, name.checkpoint, name.csv and name_*.svg. */
  TrainingRunOptions
  runOptions (const std::string& name, std::uint64_t iterations, std::uint64_t validate_every,
              std::uint64_t checkpoint_every) const
  {
    TrainingRunOptions options;
    options.iterations = iterations;
    options.validate_every = validate_every;
    options.checkpoint_every = checkpoint_every;
    options.output = path (name + ".model");
    options.checkpoint = path (name + ".checkpoint");
    options.log = path (name + ".csv");
    options.plot_prefix = path (name);
    return options;
  }

  std::string
  path (const std::string& name) const
  {
    return directory_.path () + "/" + name;
  }

  /** \brief A validator whose error is given by the trainer's iteration (1 where not given),
   * so that runs that reach an iteration by any road see the same error there; it records
   * the iterations it was asked at.
   */
  TrainingRun::Validator
  scripted (const Trainer& trainer, std::map<std::uint64_t, double> errors)
  {
    return [&trainer, errors, this] (const EmbeddingModel&, double& value, std::string&) {
      asked_.push_back (trainer.getIteration ());
      const auto found = errors.find (trainer.getIteration ());
      value = found == errors.end () ? 1.0 : found->second;
      return true;
    };
  }

  /** \brief Starts run and steps it to its end; the steps' results. */
  static std::vector<TrainingRunStep>
  runToEnd (TrainingRun& run)
  {
    std::vector<TrainingRunStep> steps;
    std::string error;
    EXPECT_TRUE (run.start (error)) << error;
    while (!run.isDone ()) {
      TrainingRunStep step;
      if (!run.step (step, error)) {
        ADD_FAILURE () << error;
        break;
      }
      steps.push_back (step);
    }
    EXPECT_TRUE (run.writeBestModel (error)) << error;
    return steps;
  }

  SyntheticFigure figure_;
  TrainerOptions options_;
  test::TemporaryDirectory directory_{"test_training_run"};
  std::vector<std::uint64_t> asked_;
};

/** \brief The log without its wall-time column, which no two runs share. */
std::string
withoutTimes (const std::string& log)
{
  std::string kept;
  std::stringstream lines (log);
  for (std::string line; std::getline (lines, line);)
    kept += line.substr (0, line.rfind (',')) + "\n";
  return kept;
}

}  // namespace

TEST (TrainingNormalization, IsFaustRsScaleWhateverTheData)
{
  const InputNormalization normalization = trainingNormalization ();
  EXPECT_EQ (normalization.mode, InputNormalization::Mode::CENTROID_RMS);
  EXPECT_EQ (normalization.target_rms, 0.3229708f);
  EXPECT_EQ (normalization.target_rms, kTrainingTargetRms);
}

TEST_F (TrainingRunTest, WritesTheModelOfTheLowestValidationError)
{
  const auto trainer = makeTrainer ();
  TrainingRun run (*trainer, runOptions ("best", 6, 2, 3));
  run.setValidator (scripted (*trainer, {{2, 0.5}, {4, 0.2}, {6, 0.4}}));
  const std::vector<TrainingRunStep> steps = runToEnd (run);
  ASSERT_EQ (steps.size (), 6u);
  EXPECT_TRUE (steps[1].improved);
  EXPECT_TRUE (steps[3].improved);
  EXPECT_TRUE (steps[5].validated);
  EXPECT_FALSE (steps[5].improved);
  EXPECT_EQ (steps[5].validation_error, 0.4);
  EXPECT_EQ (trainer->getBestIteration (), 4u);
  EXPECT_EQ (trainer->getBestError (), 0.2);

  // The file is the model of iteration 4, as a run of 4 iterations has it.
  const auto four = makeTrainer ();
  LossValues values;
  std::string error;
  for (int s = 0; s < 4; ++s)
    ASSERT_TRUE (four->step (values, error)) << error;
  ASSERT_TRUE (saveModel (four->getModel (), path ("four.model"), error)) << error;
  EXPECT_EQ (test::readFile (path ("best.model")), test::readFile (path ("four.model")));
  ASSERT_TRUE (saveModel (trainer->getModel (), path ("last.model"), error)) << error;
  EXPECT_NE (test::readFile (path ("best.model")), test::readFile (path ("last.model")));
}

TEST_F (TrainingRunTest, ValidatesOnItsCadenceAndAtTheEnd)
{
  const auto trainer = makeTrainer ();
  TrainingRun run (*trainer, runOptions ("cadence", 7, 3, 5));
  run.setValidator (scripted (*trainer, {}));
  const std::vector<TrainingRunStep> steps = runToEnd (run);
  EXPECT_EQ (asked_, (std::vector<std::uint64_t>{3, 6, 7}));
  std::vector<std::uint64_t> validated, rows, validated_rows;
  for (const TrainingRunStep& step : steps)
    if (step.validated)
      validated.push_back (step.iteration);
  for (const TrainingLogRow& row : run.getLog ()) {
    rows.push_back (row.iteration);
    if (std::isfinite (row.validation))
      validated_rows.push_back (row.iteration);
  }
  EXPECT_EQ (validated, asked_);
  EXPECT_EQ (validated_rows, asked_);
  // A row at every validation and checkpoint.
  EXPECT_EQ (rows, (std::vector<std::uint64_t>{3, 5, 6, 7}));
}

TEST_F (TrainingRunTest, ChecksAndLogsOnItsCadenceAndAtTheEnd)
{
  const auto trainer = makeTrainer ();
  TrainingRun run (*trainer, runOptions ("checkpoints", 5, 100, 2));
  run.setValidator (scripted (*trainer, {}));
  std::string error;
  ASSERT_TRUE (run.start (error)) << error;
  std::vector<std::uint64_t> checkpointed;
  double loss_sum = 0.0;
  while (!run.isDone ()) {
    TrainingRunStep step;
    ASSERT_TRUE (run.step (step, error)) << error;
    loss_sum += step.values.total;
    if (step.checkpointed)
      checkpointed.push_back (step.iteration);
    // The file holds the state of the last checkpoint, whole, whatever the iteration now.
    const auto restored = makeTrainer ();
    ASSERT_EQ (fs::exists (path ("checkpoints.checkpoint")), step.iteration >= 2);
    if (step.iteration < 2)
      continue;
    ASSERT_TRUE (loadCheckpoint (*restored, path ("checkpoints.checkpoint"), error)) << error;
    EXPECT_EQ (restored->getIteration (), checkpointed.back ());
    if (step.checkpointed)
      EXPECT_EQ (restored->serializeState (), trainer->serializeState ());
    EXPECT_EQ (test::readFile (path ("checkpoints.csv")), TrainingRun::logText (run.getLog ()));
  }
  EXPECT_EQ (checkpointed, (std::vector<std::uint64_t>{2, 4, 5}));
  ASSERT_EQ (run.getLog ().size (), 3u);
  // Each row's loss is the mean since the previous row.
  EXPECT_NEAR (2 * run.getLog ()[0].loss + 2 * run.getLog ()[1].loss + run.getLog ()[2].loss, loss_sum,
               1e-9 * loss_sum);
  EXPECT_TRUE (std::isnan (run.getLog ()[0].validation));
  EXPECT_TRUE (std::isfinite (run.getLog ()[2].validation));
  for (const char* name : {"checkpoints_loss.svg", "checkpoints_validation.svg", "checkpoints.model"})
    EXPECT_TRUE (fs::is_regular_file (path (name))) << name;
  EXPECT_FALSE (directory_.hasTemporaryFiles ());
}

TEST_F (TrainingRunTest, ResumedRunWritesTheFilesOfTheUninterruptedRun)
{
  const std::map<std::uint64_t, double> errors{{2, 0.6}, {4, 0.3}, {6, 0.1}, {8, 0.2}};
  const auto whole = makeTrainer ();
  TrainingRun uninterrupted (*whole, runOptions ("whole", 8, 2, 3));
  uninterrupted.setValidator (scripted (*whole, errors));
  runToEnd (uninterrupted);

  const auto first = makeTrainer ();
  TrainingRun part (*first, runOptions ("part", 4, 2, 3));
  part.setValidator (scripted (*first, errors));
  runToEnd (part);
  ASSERT_EQ (first->getIteration (), 4u);

  TrainingRunOptions options = runOptions ("part", 8, 2, 3);
  options.resume = true;
  const auto second = makeTrainer ();
  TrainingRun resumed (*second, options);
  resumed.setValidator (scripted (*second, errors));
  runToEnd (resumed);
  EXPECT_EQ (resumed.getFirstIteration (), 4u);
  EXPECT_EQ (resumed.getSecondsBefore (), resumed.getLog ()[2].seconds);
  EXPECT_EQ (second->getBestIteration (), 6u);
  EXPECT_EQ (test::readFile (path ("part.model")), test::readFile (path ("whole.model")));
  EXPECT_EQ (test::readFile (path ("part.checkpoint")), test::readFile (path ("whole.checkpoint")));
  EXPECT_EQ (withoutTimes (test::readFile (path ("part.csv"))), withoutTimes (test::readFile (path ("whole.csv"))));
}

TEST_F (TrainingRunTest, AStopRequestEndsTheRunWithACheckpoint)
{
  const auto trainer = makeTrainer ();
  TrainingRun run (*trainer, runOptions ("stop", 1000, 500, 500));
  run.setValidator (scripted (*trainer, {}));
  run.setStopRequest ([&] { return trainer->getIteration () == 3; });
  const std::vector<TrainingRunStep> steps = runToEnd (run);
  EXPECT_TRUE (run.isStopped ());
  ASSERT_EQ (steps.size (), 3u);
  EXPECT_TRUE (steps.back ().validated);
  EXPECT_TRUE (steps.back ().checkpointed);
  const auto restored = makeTrainer ();
  std::string error;
  ASSERT_TRUE (loadCheckpoint (*restored, path ("stop.checkpoint"), error)) << error;
  EXPECT_EQ (restored->serializeState (), trainer->serializeState ());
  EXPECT_TRUE (loadModel (path ("stop.model"), error)) << error;
  TrainingRunStep step;
  EXPECT_FALSE (run.step (step, error));
  EXPECT_EQ (error, "the run is over");

  // A time limit ends a run alike, though not as a stop.
  TrainingRunOptions limited = runOptions ("late", 1000, 500, 500);
  limited.minutes = 1e-9;
  const auto late = makeTrainer ();
  TrainingRun timed (*late, limited);
  EXPECT_EQ (runToEnd (timed).size (), 1u);
  EXPECT_FALSE (timed.isStopped ());
  EXPECT_TRUE (fs::is_regular_file (path ("late.checkpoint")));
}

TEST_F (TrainingRunTest, AnotherProcessWritesNothingAndStopsWithTheMainOne)
{
  const auto trainer = makeTrainer ();
  TrainingRun run (*trainer, runOptions ("other", 1000, 2, 2));
  run.setValidator (scripted (*trainer, {}));
  // The main process asked to stop at iteration 2: the agreement says so to this one.
  run.setProcess (1, [&] (int flags) { return flags | (trainer->getIteration () == 2 ? 1 : 0); });
  const std::vector<TrainingRunStep> steps = runToEnd (run);
  EXPECT_TRUE (run.isStopped ());
  ASSERT_EQ (steps.size (), 2u);
  EXPECT_FALSE (steps.back ().validated);
  EXPECT_TRUE (asked_.empty ());
  EXPECT_EQ (run.getLog ().size (), 1u);
  for (const char* name : {"other.model", "other.checkpoint", "other.csv", "other_loss.svg"})
    EXPECT_FALSE (fs::exists (path (name))) << name;
}

TEST_F (TrainingRunTest, BadOptionsAreRefused)
{
  const TrainingRunOptions good = runOptions ("bad", 4, 2, 2);
  std::string error;
  EXPECT_TRUE (good.check (error)) << error;
  std::vector<TrainingRunOptions> bad (7, good);
  bad[0].iterations = 0;
  bad[1].validate_every = 0;
  bad[2].checkpoint_every = 0;
  bad[3].minutes = -1.0;
  bad[4].minutes = std::nan ("");
  bad[5].output.clear ();
  bad[6].checkpoint.clear ();
  for (std::size_t i = 0; i < bad.size (); ++i) {
    error.clear ();
    EXPECT_FALSE (bad[i].check (error)) << i;
    EXPECT_FALSE (error.empty ()) << i;
    EXPECT_EQ (error.find ('\n'), std::string::npos) << i;
    const auto trainer = makeTrainer ();
    TrainingRun run (*trainer, bad[i]);
    EXPECT_FALSE (run.start (error)) << i;
  }

  // Stepping before the start is refused; so is a second start.
  const auto trainer = makeTrainer ();
  TrainingRun run (*trainer, good);
  TrainingRunStep step;
  EXPECT_FALSE (run.step (step, error));
  EXPECT_EQ (error, "the run has not started");
  ASSERT_TRUE (run.start (error)) << error;
  EXPECT_FALSE (run.start (error));
  ASSERT_TRUE (run.step (step, error)) << error;
  ASSERT_TRUE (run.step (step, error)) << error;

  // A new run does not overwrite a run's checkpoint, and a resume needs one.
  const auto again = makeTrainer ();
  TrainingRun overwriting (*again, good);
  EXPECT_FALSE (overwriting.start (error));
  EXPECT_NE (error.find ("continue that run with -resume"), std::string::npos) << error;
  TrainingRunOptions missing = runOptions ("missing", 4, 2, 2);
  missing.resume = true;
  TrainingRun resuming (*again, missing);
  EXPECT_FALSE (resuming.start (error));
  EXPECT_NE (error.find ("cannot open"), std::string::npos) << error;

  // An output that cannot be written ends the run with its reason.
  TrainingRunOptions unwritable = runOptions ("unwritable", 4, 2, 2);
  unwritable.checkpoint = path ("no/such/folder/x.checkpoint");
  const auto third = makeTrainer ();
  TrainingRun failing (*third, unwritable);
  ASSERT_TRUE (failing.start (error)) << error;
  ASSERT_TRUE (failing.step (step, error)) << error;
  EXPECT_FALSE (failing.step (step, error));
  EXPECT_NE (error.find ("x.checkpoint"), std::string::npos) << error;
}
