#pragma once

#include <pcl/symmatch/embedding_model.h>
#include <pcl/symmatch/nn/input_normalization.h>
#include <pcl/symmatch/training/trainer.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief The RMS radius every training cloud is scaled to, whatever the data's unit: the
 * mean RMS radius of FAUST-R's training shapes (0-71, bodies about 1 tall), the data the
 * paper set gamma on and the models in models/ were trained on. L_NN is a squared length
 * while the commutativity terms are unit-free, so one scale keeps gamma meaning the same on
 * any data.
 */
constexpr float kTrainingTargetRms = 0.3229708f;

/** \brief The input normalisation of the models training writes: centroid and RMS radius,
 * scaled to kTrainingTargetRms, and with Mode::PRINCIPAL_FRAME the principal frame.
 */
InputNormalization
trainingNormalization (InputNormalization::Mode mode = InputNormalization::Mode::CENTROID_RMS);

/** \brief How a training run is driven: its length, when it validates and checkpoints, and
 * where it writes.
 * \ingroup symmatch
 */
struct TrainingRunOptions
{
  /** \brief The iteration the run ends at (counted from the start of the run, across resumes). */
  std::uint64_t iterations = 10000;
  /** \brief Wall time after which the run ends as if its iterations were done (counted
   * across resumes); 0: no limit.
   */
  double minutes = 0.0;
  /** \brief Iterations between validations; the run also validates at its end. */
  std::uint64_t validate_every = 250;
  /** \brief Iterations between checkpoints; the run also writes one at its end. */
  std::uint64_t checkpoint_every = 100;
  /** \brief Where the model of the lowest validation error is written. */
  std::string output;
  /** \brief The checkpoint (saveCheckpoint). */
  std::string checkpoint;
  /** \brief The CSV log, one row per validation or checkpoint; empty: none. */
  std::string log;
  /** \brief The plots are PREFIX_loss.svg and PREFIX_validation.svg; empty: none. */
  std::string plot_prefix;
  /** \brief Continue the run of the checkpoint; otherwise an existing checkpoint is refused. */
  bool resume = false;

  /** \brief False with a one-line reason for values no run can use, and for a new run whose
   * checkpoint exists already (it would be overwritten).
   */
  bool
  check (std::string& error) const;
};

/** \brief One row of a training run's log.
 * \ingroup symmatch
 */
struct TrainingLogRow
{
  std::uint64_t iteration = 0;
  /** \brief The mean batch loss and its two terms since the previous row. */
  double loss = 0.0, nn = 0.0, regularizer = 0.0;
  /** \brief The validation error, NaN where the row has none. */
  double validation = std::numeric_limits<double>::quiet_NaN ();
  /** \brief Wall time since the start of the run, across resumes. */
  double seconds = 0.0;
};

/** \brief What one iteration of a TrainingRun did.
 * \ingroup symmatch
 */
struct TrainingRunStep
{
  /** \brief The iteration just taken. */
  std::uint64_t iteration = 0;
  /** \brief Its batch's losses. */
  LossValues values;
  /** \brief The step of the trainer alone, in seconds. */
  double step_seconds = 0.0;
  /** \brief True when this process validated after it, validation_error holding the result. */
  bool validated = false;
  double validation_error = std::numeric_limits<double>::quiet_NaN ();
  /** \brief True when the validation gave the lowest error so far (the model was written). */
  bool improved = false;
  /** \brief True when a log row was added (and, in the main process, a checkpoint written). */
  bool checkpointed = false;
};

/** \brief A training run: drives a Trainer to the run's end, validating and checkpointing on
 * cadence, keeping the model of the lowest validation error at the output path and the log
 * and plots beside it, and resuming exactly from a checkpoint.
 *
 * The run ends at TrainingRunOptions::iterations, when its time is up, or when a stop is
 * requested; its last iteration validates and checkpoints whatever the cadence. Under data
 * parallelism (Trainer::setDataParallel) every process runs one, and the main process alone
 * validates and writes; setProcess says which one this is and how the processes agree to stop.
 * The run never prints: errors come back as one line, progress as each step's result.
 * \ingroup symmatch
 */
class TrainingRun
{
public:
  /** \brief Measures a model's validation error (lower is better); false with a reason. */
  using Validator = std::function<bool (const EmbeddingModel& model, double& value, std::string& error)>;

  /** \brief Given every process's flags, their bitwise or, the same on all processes. */
  using Agreement = std::function<int (int flags)>;

  /** \brief A run of trainer, which must outlive it and have its shapes (and its initial
   * model or data parallelism) set already.
   */
  TrainingRun (Trainer& trainer, const TrainingRunOptions& options);

  /** \brief How the run measures a model at each validation. Without one the run never
   * validates, and the model written is the last one.
   */
  void
  setValidator (Validator validator)
  {
    validator_ = std::move (validator);
  }

  /** \brief This process's rank (0: the main one, which validates and writes) and how the
   * processes agree on when to stop (MPI's bitwise-or reduction), so that all stop at the
   * same iteration. The default is one process.
   */
  void
  setProcess (int rank, Agreement agree)
  {
    rank_ = rank;
    agree_ = std::move (agree);
  }

  /** \brief Asked after every iteration (e.g. whether a signal came); true in any process
   * ends the run there, with its validation and checkpoint.
   */
  void
  setStopRequest (std::function<bool ()> requested)
  {
    stop_requested_ = std::move (requested);
  }

  /** \brief Checks the options, and for a resumed run restores the trainer from the
   * checkpoint and reads the log up to its iteration. The run's clock starts here.
   */
  bool
  start (std::string& error);

  /** \brief One iteration, then the validation, log row and checkpoint its iteration calls
   * for. False with a one-line reason on an error, which ends the run.
   */
  bool
  step (TrainingRunStep& result, std::string& error);

  /** \brief True when the run has reached its iterations, its time limit or a stop. */
  bool
  isDone () const;

  /** \brief True when the run ended on a stop request (in this process or another). */
  bool
  isStopped () const
  {
    return stopped_;
  }

  /** \brief Writes the model of the lowest validation error to the output path (the main
   * process alone), as the run does at each improvement; for the run's end.
   */
  bool
  writeBestModel (std::string& error) const;

  /** \brief The iteration the run started (or resumed) at. */
  std::uint64_t
  getFirstIteration () const
  {
    return first_iteration_;
  }

  /** \brief Wall time of the run so far, across resumes. */
  double
  getElapsedSeconds () const;

  /** \brief Wall time of the earlier parts of a resumed run (the log's last row). */
  double
  getSecondsBefore () const
  {
    return seconds_before_;
  }

  /** \brief The time left before the time limit at the start (infinity without one). */
  double
  getSecondsLeft () const;

  /** \brief The time of the trainer's steps alone since start. */
  double
  getStepSeconds () const
  {
    return step_seconds_;
  }

  /** \brief The time of the first step since start, which also allocates the step's buffers. */
  double
  getFirstStepSeconds () const
  {
    return first_step_seconds_;
  }

  /** \brief The log's rows, the earlier parts' of a resumed run included. */
  const std::vector<TrainingLogRow>&
  getLog () const
  {
    return log_;
  }

  /** \brief The log as the CSV file holds it. */
  static std::string
  logText (const std::vector<TrainingLogRow>& rows);

  /** \brief The run's options. */
  const TrainingRunOptions&
  getOptions () const
  {
    return options_;
  }

private:
  bool
  isMain () const
  {
    return rank_ == 0;
  }

  bool
  validate (TrainingLogRow& row, TrainingRunStep& result, std::string& error);

  bool
  checkpoint (std::string& error) const;

  Trainer& trainer_;
  TrainingRunOptions options_;
  Validator validator_;
  int rank_ = 0;
  Agreement agree_;
  std::function<bool ()> stop_requested_;
  bool started_ = false, stopped_ = false, out_of_time_ = false;
  std::uint64_t first_iteration_ = 0;
  std::chrono::steady_clock::time_point start_time_;
  double seconds_before_ = 0.0, step_seconds_ = 0.0, first_step_seconds_ = 0.0;
  std::vector<TrainingLogRow> log_;
  LossValues sum_;  // of the losses since the last log row
  int summed_ = 0;
};

}  // namespace symmatch
}  // namespace pcl
