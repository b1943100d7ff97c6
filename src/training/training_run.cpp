#include "common/atomic_file.h"
#include "common/whole_file.h"
#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/training/checkpoint.h>
#include <pcl/symmatch/training/training_run.h>
#include <pcl/symmatch/visualization/svg_plot.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace pcl {
namespace symmatch {

namespace {

/** \brief The rows of a log written by an earlier part of this run, up to iteration. */
std::vector<TrainingLogRow>
readLog (const std::string& path, std::uint64_t iteration)
{
  std::vector<TrainingLogRow> rows;
  std::string bytes, error;
  if (!readWholeFile (path, bytes, error))
    return rows;  // no earlier log: the run's rows start here
  std::istringstream in (bytes);
  std::string line;
  std::getline (in, line);  // header
  while (std::getline (in, line)) {
    TrainingLogRow row;
    unsigned long long it;
    if (std::sscanf (line.c_str (), "%llu,%lf,%lf,%lf,%lf,%lf", &it, &row.loss, &row.nn, &row.regularizer,
                     &row.validation, &row.seconds) == 6 &&
        it <= iteration) {
      row.iteration = it;
      rows.push_back (row);
    }
  }
  return rows;
}

bool
writePlots (const std::string& prefix, const std::vector<TrainingLogRow>& rows, std::string& error)
{
  std::vector<double> iterations, losses, validation_iterations, validations;
  for (const TrainingLogRow& row : rows) {
    iterations.push_back (double (row.iteration));
    losses.push_back (row.loss);
    if (std::isfinite (row.validation)) {
      validation_iterations.push_back (double (row.iteration));
      validations.push_back (100.0 * row.validation);
    }
  }
  SvgPlot loss ("training loss", "iteration", "mean batch loss");
  loss.addCurve ("loss", iterations, losses);
  SvgPlot validation ("validation", "iteration", "mean geodesic error x100");
  validation.addCurve ("validation", validation_iterations, validations);
  return loss.save (prefix + "_loss.svg", error) && validation.save (prefix + "_validation.svg", error);
}

}  // namespace

InputNormalization
trainingNormalization (InputNormalization::Mode mode)
{
  InputNormalization normalization;
  normalization.mode = mode;
  normalization.target_rms = kTrainingTargetRms;
  return normalization;
}

bool
TrainingRunOptions::check (std::string& error) const
{
  if (iterations < 1 || validate_every < 1 || checkpoint_every < 1) {
    error = "a run needs at least 1 iteration, and validations and checkpoints every 1 or more";
    return false;
  }
  if (!(minutes >= 0) || !std::isfinite (minutes)) {
    error = "the time limit must be 0 (none) or a positive number of minutes";
    return false;
  }
  if (output.empty () || checkpoint.empty ()) {
    error = "a run needs an output model path and a checkpoint path";
    return false;
  }
  std::error_code code;
  if (!resume && std::filesystem::exists (checkpoint, code)) {
    error = checkpoint + " exists: continue that run with -resume, or remove it to start again";
    return false;
  }
  return true;
}

TrainingRun::TrainingRun (Trainer& trainer, const TrainingRunOptions& options)
: trainer_ (trainer), options_ (options), agree_ ([] (int flags) { return flags; })
{}

bool
TrainingRun::start (std::string& error)
{
  if (started_) {
    error = "the run has started already";
    return false;
  }
  if (!options_.check (error))
    return false;
  if (options_.resume) {
    if (!loadCheckpoint (trainer_, options_.checkpoint, error))
      return false;
    if (!options_.log.empty ())
      log_ = readLog (options_.log, trainer_.getIteration ());
  }
  first_iteration_ = trainer_.getIteration ();
  seconds_before_ = log_.empty () ? 0.0 : log_.back ().seconds;
  start_time_ = std::chrono::steady_clock::now ();
  started_ = true;
  return true;
}

bool
TrainingRun::isDone () const
{
  return trainer_.getIteration () >= options_.iterations || stopped_ || out_of_time_;
}

double
TrainingRun::getElapsedSeconds () const
{
  return seconds_before_ + std::chrono::duration<double> (std::chrono::steady_clock::now () - start_time_).count ();
}

double
TrainingRun::getSecondsLeft () const
{
  return options_.minutes > 0 ? 60.0 * options_.minutes - seconds_before_ : std::numeric_limits<double>::infinity ();
}

bool
TrainingRun::step (TrainingRunStep& result, std::string& error)
{
  if (!started_ || isDone ()) {
    error = started_ ? "the run is over" : "the run has not started";
    return false;
  }
  result = TrainingRunStep ();
  const auto step_start = std::chrono::steady_clock::now ();
  if (!trainer_.step (result.values, error))
    return false;
  result.step_seconds = std::chrono::duration<double> (std::chrono::steady_clock::now () - step_start).count ();
  result.iteration = trainer_.getIteration ();
  if (result.iteration == first_iteration_ + 1)
    first_step_seconds_ = result.step_seconds;
  step_seconds_ += result.step_seconds;
  sum_.total += result.values.total;
  sum_.nn += result.values.nn;
  sum_.regularizer += result.values.regularizer;
  ++summed_;
  // The main process's clock decides, and a stop requested in any process stops all of them.
  const bool requested = stop_requested_ && stop_requested_ ();
  const bool late = isMain () && options_.minutes > 0 && getElapsedSeconds () >= 60.0 * options_.minutes;
  const int flags = agree_ ((requested ? 1 : 0) | (late ? 2 : 0));
  stopped_ = flags & 1;
  out_of_time_ = flags & 2;
  const std::uint64_t it = result.iteration;
  const bool last = it == options_.iterations || out_of_time_ || stopped_;
  if (it % options_.validate_every != 0 && it % options_.checkpoint_every != 0 && !last)
    return true;
  TrainingLogRow row;
  row.iteration = it;
  row.loss = sum_.total / summed_;
  row.nn = sum_.nn / summed_;
  row.regularizer = sum_.regularizer / summed_;
  row.seconds = getElapsedSeconds ();
  if ((it % options_.validate_every == 0 || last) && !validate (row, result, error))
    return false;
  log_.push_back (row);
  sum_ = LossValues ();
  summed_ = 0;
  result.checkpointed = true;
  return checkpoint (error);
}

bool
TrainingRun::validate (TrainingLogRow& row, TrainingRunStep& result, std::string& error)
{
  if (!isMain () || !validator_)
    return true;
  if (!validator_ (trainer_.getModel (), row.validation, error))
    return false;
  result.validated = true;
  result.validation_error = row.validation;
  result.improved = trainer_.recordValidation (row.validation);
  return !result.improved || writeBestModel (error);
}

bool
TrainingRun::checkpoint (std::string& error) const
{
  if (!isMain ())
    return true;
  if (!saveCheckpoint (trainer_, options_.checkpoint, error))
    return false;
  const std::string text = logText (log_);
  if (!options_.log.empty () && !replaceFileContents (options_.log, text, error))
    return false;
  return options_.plot_prefix.empty () || writePlots (options_.plot_prefix, log_, error);
}

bool
TrainingRun::writeBestModel (std::string& error) const
{
  return !isMain () || saveModel (*trainer_.getBestModel (), options_.output, error);
}

std::string
TrainingRun::logText (const std::vector<TrainingLogRow>& rows)
{
  std::string text = "iteration,loss,nn,regularizer,validation,seconds\n";
  char line[256];
  for (const TrainingLogRow& row : rows) {
    std::snprintf (line, sizeof line, "%llu,%.6g,%.6g,%.6g,%.6g,%.1f\n", (unsigned long long)row.iteration, row.loss,
                   row.nn, row.regularizer, row.validation, row.seconds);
    text += line;
  }
  return text;
}

}  // namespace symmatch
}  // namespace pcl
