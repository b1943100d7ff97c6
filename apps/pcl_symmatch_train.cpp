// Trains the embedding network on a benchmark's training shapes (or your own), with
// validation, the best model kept, checkpoints and exact resume (doc/training.md).
#include "support/inputs.h"
#include "support/options.h"
#include "support/outputs.h"
#include "support/processes.h"
#include "support/progress_bar.h"

#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/training/checkpoint.h>
#include <pcl/symmatch/training/trainer.h>
#include <pcl/symmatch/training/validation.h>
#include <pcl/symmatch/visualization/svg_plot.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

using namespace pcl::console;
using namespace pcl::symmatch;

namespace {

std::atomic<int> stop_signal{0};

extern "C" void
onSignal (int signal)
{
  stop_signal = signal;
}

void
printUsage (const char* program)
{
  print_info ("Usage: %s [options] <output.model>\n"
              "Trains the embedding network on the training shapes of a benchmark and writes the model\n"
              "with the lowest validation error.\n"
              "  -data DIR             folder holding faust_r/, faust_a/, scape_a/ (default: $SYMMATCH_DATA)\n"
              "  -dataset NAME         faust_r (default), faust_a or scape_a\n"
              "  -folder DIR           instead of -data/-dataset: your own data (doc/evaluation.md)\n"
              "  -objective O          sup (default), unsup, nn or nn_nnsym\n"
              "  -nn_loss L            how a soft map is held to the ground truth where the objective has\n"
              "                        an L_NN term: position (default, the paper's L_NN: the row's\n"
              "                        mean position) or likelihood (-log of the row's weight on the\n"
              "                        true point; doc/training.md)\n"
              "  -gamma F              weight of the second term (default: 1 for sup and nn_nnsym, 0.2 for unsup)\n"
              "  -tau F                soft-map temperature (default 0.3)\n"
              "  -k N                  embedding size (default 20)\n"
              "  -lr F                 Adam learning rate (default 1e-4)\n"
              "  -schedule S           constant (default, the paper's) or cosine: the rate falls from -lr\n"
              "                        to 0 along a half cosine over -iterations\n"
              "  -pairs N              pairs per iteration (default 8)\n"
              "  -points N             points per cloud (default 3000)\n"
              "  -iterations N         iterations (default 10000)\n"
              "  -minutes F            stop after this much wall time, as if the iterations were done\n"
              "  -comm_rows N          rows of the unsupervised commutativity estimator (default 256)\n"
              "  -subsampling S        random (default) or farthest: how the points of a cloud are drawn\n"
              "  -noise F              Gaussian noise sigma as a fraction of the height (default 0: off)\n"
              "  -outliers F           fraction of points replaced by uniform ones in the box (default 0)\n"
              "  -scale F              largest random stretch of each axis, as 1 + F (default 0: off)\n"
              "  -rotation F           largest random rotation about the up axis, radians (default 0)\n"
              "  -mirror F             probability that a cloud is its shape's mirror image, its ground\n"
              "                        truth carried over by the symmetry (needs it; default 0: off)\n"
              "  -validation_shapes N  the last N training shapes are held out for validation (default 8)\n"
              "  -validation_pairs N   validation pairs (default 20)\n"
              "  -validation_rows N    ground-truth rows measured per pair (default 1000)\n"
              "  -validate_every N     iterations between validations (default 250)\n"
              "  -checkpoint FILE      checkpoint (default: <output>.checkpoint)\n"
              "  -checkpoint_every N   iterations between checkpoints (default 100)\n"
              "  -resume               continue the run of the checkpoint\n"
              "  -init FILE            start from this model's weights instead of random ones\n"
              "                        (fine-tuning; same -k; not with -resume)\n"
              "  -log FILE             CSV log (default: <output>.csv)\n"
              "  -plot PREFIX          loss and validation curves as PREFIX_loss.svg, PREFIX_validation.svg\n"
              "                        (default: <output> without .model)\n"
              "  -seed N               seed of initialisation and sampling (default 1)\n"
              "  -threads N            threads (default: all cores)\n"
              "  -memory_limit GB      refuse a step estimated to need more memory (default: 90%% of this\n"
              "                        machine's)\n"
              "  -h                    this help\n"
              "SIGINT or SIGTERM writes a checkpoint and the best model, then stops; -resume continues.\n",
              program);
}

struct LogRow
{
  std::uint64_t iteration;
  double loss, nn, regularizer, validation, seconds;
};

std::string
logText (const std::vector<LogRow>& rows)
{
  std::string text = "iteration,loss,nn,regularizer,validation,seconds\n";
  char line[256];
  for (const LogRow& row : rows) {
    std::snprintf (line, sizeof line, "%llu,%.6g,%.6g,%.6g,%.6g,%.1f\n", (unsigned long long)row.iteration, row.loss,
                   row.nn, row.regularizer, row.validation, row.seconds);
    text += line;
  }
  return text;
}

/** \brief The rows of a log written by an earlier part of this run, up to iteration. */
std::vector<LogRow>
readLog (const std::string& path, std::uint64_t iteration)
{
  std::vector<LogRow> rows;
  std::ifstream in (path);
  std::string line;
  std::getline (in, line);  // header
  while (std::getline (in, line)) {
    LogRow row;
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
writePlots (const std::string& prefix, const std::vector<LogRow>& rows)
{
  std::vector<double> iterations, losses, validation_iterations, validations;
  for (const LogRow& row : rows) {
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
  std::string error;
  if (loss.save (prefix + "_loss.svg", error) && validation.save (prefix + "_validation.svg", error))
    return true;
  print_error ("%s\n", error.c_str ());
  return false;
}

}  // namespace

int
main (int argc, char** argv)
{
  const program::Processes processes (argc, argv);
  if (processes.isUnsupported ()) {
    print_error ("started by mpirun, but this program was built without MPI\n");
    return 1;
  }
  if (!processes.isMain ())
    pcl::console::setVerbosityLevel (pcl::console::L_ERROR);  // one process speaks
  std::vector<std::string> files;
  const int status = program::parseArguments (argc, argv,
                                              {"-data",
                                               "-dataset",
                                               "-folder",
                                               "-objective",
                                               "-nn_loss",
                                               "-gamma",
                                               "-tau",
                                               "-k",
                                               "-lr",
                                               "-schedule",
                                               "-pairs",
                                               "-points",
                                               "-iterations",
                                               "-minutes",
                                               "-comm_rows",
                                               "-subsampling",
                                               "-noise",
                                               "-outliers",
                                               "-scale",
                                               "-rotation",
                                               "-mirror",
                                               "-validation_shapes",
                                               "-validation_pairs",
                                               "-validation_rows",
                                               "-validate_every",
                                               "-checkpoint",
                                               "-checkpoint_every",
                                               "-init",
                                               "-log",
                                               "-plot",
                                               "-seed",
                                               "-threads",
                                               "-memory_limit"},
                                              {"-resume"}, 1, "one output model path", printUsage, files);
  if (status >= 0)
    return status;
  std::string error;
  const std::string output = files[0];
  const std::string stem = output.size () > 6 && output.compare (output.size () - 6, 6, ".model") == 0
                               ? output.substr (0, output.size () - 6)
                               : output;
  std::string objective = "sup", nn_loss = "position", subsampling = "random", schedule = "constant";
  std::string checkpoint_path = stem + ".checkpoint", log_path = stem + ".csv", plot_prefix = stem, init_path;
  parse_argument (argc, argv, "-objective", objective);
  parse_argument (argc, argv, "-nn_loss", nn_loss);
  parse_argument (argc, argv, "-subsampling", subsampling);
  parse_argument (argc, argv, "-schedule", schedule);
  parse_argument (argc, argv, "-checkpoint", checkpoint_path);
  parse_argument (argc, argv, "-log", log_path);
  parse_argument (argc, argv, "-plot", plot_prefix);
  parse_argument (argc, argv, "-init", init_path);

  TrainerOptions options;
  if (!parseObjective (objective, options.loss.objective)) {
    print_error ("unknown objective '%s' (sup, unsup, nn or nn_nnsym)\n", objective.c_str ());
    return 1;
  }
  if (!parseMatchLoss (nn_loss, options.loss.match_loss)) {
    print_error ("unknown nn_loss '%s' (position or likelihood)\n", nn_loss.c_str ());
    return 1;
  }
  if (!parseSubsampling (subsampling, options.augmentation.subsampling)) {
    print_error ("unknown subsampling '%s' (random or farthest)\n", subsampling.c_str ());
    return 1;
  }
  options.loss.gamma = defaultGamma (options.loss.objective);
  if (!program::readOption (argc, argv, "-gamma", 0.0, options.loss.gamma) ||
      !program::readOption (argc, argv, "-tau", 0.0, options.loss.tau) ||
      !program::readOption (argc, argv, "-lr", 0.0, options.learning_rate) ||
      !program::readOption (argc, argv, "-noise", 0.0, options.augmentation.noise) ||
      !program::readOption (argc, argv, "-outliers", 0.0, options.augmentation.outliers) ||
      !program::readOption (argc, argv, "-scale", 0.0, options.augmentation.scale) ||
      !program::readOption (argc, argv, "-rotation", 0.0, options.augmentation.rotation) ||
      !program::readOption (argc, argv, "-mirror", 0.0, options.augmentation.mirror))
    return 1;
  int k = 20, iterations = 10000, comm_rows = 256, validation_shapes = 8, validation_pairs = 20, validation_rows = 1000,
      validate_every = 250, checkpoint_every = 100, seed = 1, threads = 0;
  double minutes = 0.0, memory_limit = 0.9 * program::physicalMemoryGb ();
  if (!program::readOption (argc, argv, "-minutes", 0.0, minutes) ||
      !program::readOption (argc, argv, "-memory_limit", 0.0, memory_limit) ||
      !program::readOption (argc, argv, "-k", 1, k) || !program::readOption (argc, argv, "-pairs", 1, options.pairs) ||
      !program::readOption (argc, argv, "-points", 2, options.points) ||
      !program::readOption (argc, argv, "-iterations", 1, iterations) ||
      !program::readOption (argc, argv, "-comm_rows", 1, comm_rows) ||
      !program::readOption (argc, argv, "-validation_shapes", 2, validation_shapes) ||
      !program::readOption (argc, argv, "-validation_pairs", 1, validation_pairs) ||
      !program::readOption (argc, argv, "-validation_rows", 1, validation_rows) ||
      !program::readOption (argc, argv, "-validate_every", 1, validate_every) ||
      !program::readOption (argc, argv, "-checkpoint_every", 1, checkpoint_every) ||
      !program::readOption (argc, argv, "-seed", 0, seed) || !program::readOption (argc, argv, "-threads", 0, threads))
    return 1;
  if (schedule != "constant" && schedule != "cosine") {
    print_error ("unknown schedule '%s' (constant or cosine)\n", schedule.c_str ());
    return 1;
  }
  options.cosine_iterations = schedule == "cosine" ? std::uint64_t (iterations) : 0;
  options.loss.comm_rows = comm_rows;
  options.seed = std::uint64_t (seed);
  options.threads = threads;
  if (!options.check (error)) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  // Outputs that cannot be written are found now, not after hours of training.
  for (const std::string& path : {output, checkpoint_path, log_path, plot_prefix + "_loss.svg"})
    if (!program::checkOutputFolder (path))
      return 1;
  const bool resume = find_switch (argc, argv, "-resume");
  std::error_code code;
  if (!resume && std::filesystem::exists (checkpoint_path, code)) {
    print_error ("%s exists: continue that run with -resume, or remove it to start again\n", checkpoint_path.c_str ());
    return 1;
  }
  // A resumed run's weights are the checkpoint's; an initial model would be silently ignored.
  if (resume && !init_path.empty ()) {
    print_error ("-init starts a run and -resume continues one: give one of them\n");
    return 1;
  }
  EmbeddingModel::Ptr initial;
  if (!init_path.empty () && !(initial = loadModel (init_path, error))) {
    print_error ("-init: %s\n", error.c_str ());
    return 1;
  }

  // The data: training shapes, and the last ones of the split held out for validation.
  DatasetDescription dataset;
  std::string dataset_name;
  if (!program::readDataset (argc, argv, {}, dataset_name, dataset))
    return 1;
  if (dataset.train.size () < std::size_t (validation_shapes) + 2) {
    print_error ("%s has %zu training shapes: too few to hold out %d for validation\n", dataset.name.c_str (),
                 dataset.train.size (), validation_shapes);
    return 1;
  }
  pcl::console::TicToc timer;
  timer.tic ();
  std::vector<TrainingShape> training;
  std::vector<DatasetShape> held_out;
  for (std::size_t i = 0; i < dataset.train.size (); ++i) {
    DatasetShape shape;
    if (!loadDatasetShape (dataset, dataset.train[i], shape, error)) {
      print_error ("%s\n", error.c_str ());
      return 1;
    }
    if (i + std::size_t (validation_shapes) >= dataset.train.size ()) {
      held_out.push_back (std::move (shape));
      continue;
    }
    TrainingShape prepared;
    if (!makeTrainingShape (shape, prepared, error)) {
      print_error ("%s: %s\n", shape.name.c_str (), error.c_str ());
      return 1;
    }
    training.push_back (std::move (prepared));
  }
  // The network sees every cloud at one scale whatever the data's unit, so that L_NN, a squared
  // length, weighs the same against the unit-free regularisers and gamma means the same on any
  // data: the scale of FAUST-R's training shapes (their mean RMS radius, a body about 1 tall),
  // the data the paper set gamma on and the models in models/ were trained on.
  InputNormalization normalization;
  normalization.target_rms = 0.3229708f;
  PointNetConfig config;
  config.embedding_size = k;
  Trainer trainer (options, config, normalization);
  if ((initial && !trainer.setInitialModel (*initial, error)) || !trainer.setShapes (std::move (training), error) ||
      (processes.getSize () > 1 &&
       !trainer.setDataParallel (processes.getRank (), processes.getSize (), processes.getReducer (), error))) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  // Nothing of a step is allocated yet: refuse one that would not fit.
  const double gigabyte = 1024.0 * 1024.0 * 1024.0, step_gb = trainer.getStepBytes () / gigabyte;
  if (step_gb > memory_limit) {
    print_error ("%d pairs of %d points need about %.1f GB a step%s, more than the memory limit of %.1f GB "
                 "(-memory_limit): use fewer -points or -pairs\n",
                 options.pairs, options.points, step_gb, processes.getSize () > 1 ? " per process" : "", memory_limit);
    return 1;
  }
  Validation validation;
  if (!validation.setShapes (std::move (held_out), std::size_t (validation_pairs), std::size_t (validation_rows),
                             options.seed + 3, error)) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  print_info ("%s: %zu training shapes, %zu validation pairs of %zu rows; %.1f s\n", dataset.name.c_str (),
              dataset.train.size () - std::size_t (validation_shapes), validation.getPairCount (),
              validation.getRowCount (), timer.toc () / 1000.0);

  std::vector<LogRow> log;
  if (resume) {
    if (!loadCheckpoint (trainer, checkpoint_path, error)) {
      print_error ("%s\n", error.c_str ());
      return 1;
    }
    log = readLog (log_path, trainer.getIteration ());
    print_info ("resumed at iteration %llu (best validation %.4f at %llu)\n",
                (unsigned long long)trainer.getIteration (), trainer.getBestError (),
                (unsigned long long)trainer.getBestIteration ());
  }
  print_info ("training %s, %d process%s\n", trainer.getOptions ().describe ().c_str (), processes.getSize (),
              processes.getSize () > 1 ? "es" : "");

  std::signal (SIGINT, onSignal);
  std::signal (SIGTERM, onSignal);
  const auto start = std::chrono::steady_clock::now ();
  const double seconds_before = log.empty () ? 0.0 : log.back ().seconds;
  const auto elapsed = [&] {
    return seconds_before + std::chrono::duration<double> (std::chrono::steady_clock::now () - start).count ();
  };
  const auto writeBest = [&] {
    if (!processes.isMain ())
      return true;
    const EmbeddingModel::Ptr best = trainer.getBestModel ();
    if (!saveModel (*best, output, error)) {
      print_error ("%s\n", error.c_str ());
      return false;
    }
    return true;
  };
  const auto validate = [&] (LogRow& row) {
    if (!processes.isMain ())
      return true;
    if (!validation.evaluate (trainer.getModel (), trainer.getOptions ().threads, row.validation, error)) {
      print_error ("%s\n", error.c_str ());
      return false;
    }
    return !trainer.recordValidation (row.validation) || writeBest ();
  };
  const auto checkpoint = [&] {
    if (!processes.isMain ())
      return true;
    if (!saveCheckpoint (trainer, checkpoint_path, error)) {
      print_error ("%s\n", error.c_str ());
      return false;
    }
    return program::writeTextFile (log_path, logText (log)) && writePlots (plot_prefix, log);
  };

  const std::uint64_t first = trainer.getIteration ();
  program::ProgressBar progress (std::size_t (iterations), "iterations", std::size_t (first),
                                 minutes > 0 ? 60.0 * minutes - seconds_before
                                             : std::numeric_limits<double>::infinity ());
  LossValues sum;
  int summed = 0;
  double step_seconds = 0.0;  // in this process, steps alone
  // A process's first step also allocates the step's buffers; the others are what the
  // numeric core's benchmark predicts (it, too, times the steps after a first one).
  double first_step_seconds = 0.0;
  bool out_of_time = false, stopped = false;
  while (trainer.getIteration () < std::uint64_t (iterations) && !stopped && !out_of_time) {
    LossValues values;
    const auto step_start = std::chrono::steady_clock::now ();
    if (!trainer.step (values, error)) {
      print_error ("%s\n", error.c_str ());
      return processes.fail ();
    }
    const double seconds = std::chrono::duration<double> (std::chrono::steady_clock::now () - step_start).count ();
    if (trainer.getIteration () == first + 1)
      first_step_seconds = seconds;
    step_seconds += seconds;
    sum.total += values.total;
    sum.nn += values.nn;
    sum.regularizer += values.regularizer;
    ++summed;
    const std::uint64_t it = trainer.getIteration ();
    // The main process's clock decides, and a signal to any process stops all of them.
    const int flags = processes.agree ((stop_signal ? 1 : 0) |
                                       (processes.isMain () && minutes > 0 && elapsed () >= 60.0 * minutes ? 2 : 0));
    stopped = flags & 1;
    out_of_time = flags & 2;
    const bool last = it == std::uint64_t (iterations) || out_of_time || stopped;
    if (it % std::uint64_t (validate_every) == 0 || it % std::uint64_t (checkpoint_every) == 0 || last) {
      LogRow row{it, sum.total / summed, sum.nn / summed, sum.regularizer / summed, NAN, elapsed ()};
      if ((it % std::uint64_t (validate_every) == 0 || last) && !validate (row))
        return processes.fail ();
      log.push_back (row);
      sum = LossValues ();
      summed = 0;
      if (!checkpoint ())
        return processes.fail ();
    }
    char status[96];
    std::snprintf (status, sizeof status, "loss %.4f, best validation %.4f", values.total, trainer.getBestError ());
    if (processes.isMain ())
      progress.update (std::size_t (it), status);
  }
  if (!writeBest ())
    return 1;
  const std::uint64_t done = trainer.getIteration () - first;
  if (done > 0) {
    char after_first[64] = "";
    if (done > 1)
      std::snprintf (after_first, sizeof after_first, "; after the first step %.3f s",
                     (step_seconds - first_step_seconds) / double (done - 1));
    print_info ("%llu iterations in %.0f s: %.3f s each, the steps alone %.3f s (%.1f GFLOP/s)%s\n",
                (unsigned long long)done, elapsed () - seconds_before, (elapsed () - seconds_before) / double (done),
                step_seconds / double (done), trainer.getStepFlops () * double (done) / step_seconds * 1e-9,
                after_first);
  }
  print_info ("best validation error %.4f (x100: %.2f) at iteration %llu; wrote %s\n", trainer.getBestError (),
              100.0 * trainer.getBestError (), (unsigned long long)trainer.getBestIteration (), output.c_str ());
  if (stopped) {
    const int signal = stop_signal ? int (stop_signal) : SIGTERM;  // another process got it
    if (processes.isMain ())
      print_error ("stopped by signal %d at iteration %llu; the checkpoint is written, continue with -resume\n", signal,
                   (unsigned long long)trainer.getIteration ());
    return 128 + signal;
  }
  return 0;
}
