// Trains the embedding network on a benchmark's training shapes (or your own), with
// validation, the best model kept, checkpoints and exact resume (doc/training.md).
#include "support/inputs.h"
#include "support/options.h"
#include "support/outputs.h"
#include "support/processes.h"
#include "support/progress_bar.h"

#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/training/trainer.h>
#include <pcl/symmatch/training/training_run.h>
#include <pcl/symmatch/training/validation.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>

#include <atomic>
#include <csignal>
#include <cstdio>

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
              "  -dataset NAMES        faust_r (default), faust_a or scape_a, or several, comma-separated\n"
              "                        (faust_r,scape_a): pairs are drawn within a dataset, and the\n"
              "                        validation error is the mean of the datasets'\n"
              "  -folder DIRS          instead of -data/-dataset: your own data (doc/evaluation.md),\n"
              "                        one folder or several, comma-separated\n"
              "  -objective O          sup (default), unsup, nn or nn_nnsym\n"
              "  -nn_loss L            how a soft map is held to the ground truth where the objective has\n"
              "                        an L_NN term: position (default, the paper's L_NN: the row's\n"
              "                        mean position) or likelihood (-log of the row's weight on the\n"
              "                        true point; doc/training.md)\n"
              "  -gamma F              weight of the second term (default: 1 for sup and nn_nnsym, 0.2 for unsup)\n"
              "  -tau F                soft-map temperature (default 0.3)\n"
              "  -k N                  embedding size (default 20)\n"
              "  -local_radius F       radius of the first layer's local support, in the frame's units\n"
              "                        (a body's RMS distance to its centroid is 0.323; default 0: off;\n"
              "                        with -init of a model without it, the model grows it)\n"
              "  -lr F                 Adam learning rate (default 1e-4)\n"
              "  -schedule S           constant (default, the paper's) or cosine: the rate falls from -lr\n"
              "                        to 0 along a half cosine over -iterations\n"
              "  -pairs N              pairs per iteration (default 8)\n"
              "  -points N             points per cloud (default 3000)\n"
              "  -iterations N         iterations (default 10000)\n"
              "  -minutes F            stop after this much wall time, as if the iterations were done\n"
              "  -comm_rows N          rows of the unsupervised commutativity estimator (default 256)\n"
              "  -subsampling S        random (default) or farthest: how the points of a cloud are drawn\n"
              "                        from the vertices; or surface: area-weighted points on the\n"
              "                        triangles, as a scanner samples a body\n"
              "  -uneven F             with -subsampling surface, the probability that a cloud is\n"
              "                        sampled ten times more densely on one side (default 0)\n"
              "  -noise F              Gaussian noise sigma as a fraction of the height (default 0: off)\n"
              "  -outliers F           fraction of points replaced by uniform ones in the box (default 0)\n"
              "  -scale F              largest random stretch of each axis, as 1 + F (default 0: off)\n"
              "  -frame F              the frame the model sees a cloud in: centroid (default: the cloud's\n"
              "                        own axes, centred and scaled) or principal (its principal axes,\n"
              "                        so that the model does not depend on how a cloud is turned;\n"
              "                        doc/training.md)\n"
              "  -rotation F           largest random rotation about the up axis, radians (default 0;\n"
              "                        not with -frame principal)\n"
              "  -mirror F             probability that a cloud is its shape's mirror image, its ground\n"
              "                        truth carried over by the symmetry (needs it; default 0: off)\n"
              "  -mirror_truth S       symmetry (default: the dataset's symmetry ground truth) or nearest:\n"
              "                        the shapes' mirror-nearest vertices, agreed on by all of them through\n"
              "                        their rows, no symmetry file read (for data without symmetry ground\n"
              "                        truth; not with sup or nn_nnsym; doc/training.md)\n"
              "  -partial F            probability that a pair's first cloud is a partial shape (cut by\n"
              "                        one or two planes, or holed by balls; default 0: off)\n"
              "  -turn F               weight of the turn loss (default 0: off; with -frame principal): each\n"
              "                        pair's first cloud is also seen in another turn of its frame, which\n"
              "                        must score -turn_margin worse than in its own, so that the model\n"
              "                        learns to choose turns (doc/training.md, \"Frames\")\n"
              "  -turn_margin F        the margin of the turn loss (default 0.2)\n"
              "  -validation_shapes N  the last N training shapes of each dataset are held out for\n"
              "                        validation (default 8)\n"
              "  -validation_pairs N   validation pairs of each dataset (default 20)\n"
              "  -validation_rows N    ground-truth rows measured per pair (default 1000)\n"
              "  -validate_every N     iterations between validations (default 250)\n"
              "  -checkpoint FILE      checkpoint (default: <output>.checkpoint)\n"
              "  -checkpoint_every N   iterations between checkpoints (default 100)\n"
              "  -resume               continue the run of the checkpoint\n"
              "  -init FILE            start from this model's weights instead of random ones\n"
              "                        (fine-tuning; same -k and -local_radius, or a model without local\n"
              "                        support; not with -resume)\n"
              "  -reference_only       with -init and -frame principal: no training; write the initial\n"
              "                        model with the reference embeddings its frames are chosen by made\n"
              "                        anew from these training shapes, as a run ending there would\n"
              "                        (brings a model of an earlier build to this build's frame choice)\n"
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

/** \brief What the command line asks for: the trainer's and the run's options, and the rest. */
struct Settings
{
  TrainerOptions trainer;
  TrainingRunOptions run;
  PointNetConfig config;
  int validation_shapes = 8, validation_pairs = 20, validation_rows = 1000;
  double memory_limit = 0.9 * program::physicalMemoryGb ();
  EmbeddingModel::Ptr initial;
  bool reference_only = false;
  InputNormalization::Mode frame = InputNormalization::Mode::CENTROID_RMS;
};

/** \brief Reads and checks the command line; -1 to go on, else the exit code. */
int
readSettings (int argc, char** argv, Settings& settings)
{
  std::vector<std::string> files;
  const int status =
      program::parseArguments (argc, argv,
                               {"-data",
                                "-dataset",
                                "-folder",
                                "-objective",
                                "-nn_loss",
                                "-gamma",
                                "-tau",
                                "-k",
                                "-local_radius",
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
                                "-frame",
                                "-mirror",
                                "-mirror_truth",
                                "-partial",
                                "-turn",
                                "-turn_margin",
                                "-uneven",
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
                               {"-resume", "-reference_only"}, 1, "one output model path", printUsage, files);
  if (status >= 0)
    return status;
  TrainerOptions& options = settings.trainer;
  TrainingRunOptions& run = settings.run;
  run.output = files[0];
  const std::string stem = run.output.size () > 6 && run.output.compare (run.output.size () - 6, 6, ".model") == 0
                               ? run.output.substr (0, run.output.size () - 6)
                               : run.output;
  std::string objective = "sup", nn_loss = "position", subsampling = "random", schedule = "constant", init_path,
              frame = "centroid", mirror_truth = "symmetry";
  run.checkpoint = stem + ".checkpoint";
  run.log = stem + ".csv";
  run.plot_prefix = stem;
  parse_argument (argc, argv, "-objective", objective);
  parse_argument (argc, argv, "-nn_loss", nn_loss);
  parse_argument (argc, argv, "-subsampling", subsampling);
  parse_argument (argc, argv, "-mirror_truth", mirror_truth);
  parse_argument (argc, argv, "-schedule", schedule);
  parse_argument (argc, argv, "-checkpoint", run.checkpoint);
  parse_argument (argc, argv, "-log", run.log);
  parse_argument (argc, argv, "-plot", run.plot_prefix);
  parse_argument (argc, argv, "-init", init_path);
  parse_argument (argc, argv, "-frame", frame);

  if (!parseObjective (objective, options.loss.objective)) {
    print_error ("unknown objective '%s' (sup, unsup, nn or nn_nnsym)\n", objective.c_str ());
    return 1;
  }
  if (!parseMatchLoss (nn_loss, options.loss.match_loss)) {
    print_error ("unknown nn_loss '%s' (position or likelihood)\n", nn_loss.c_str ());
    return 1;
  }
  if (frame != "centroid" && frame != "principal") {
    print_error ("unknown frame '%s' (centroid or principal)\n", frame.c_str ());
    return 1;
  }
  settings.frame =
      frame == "principal" ? InputNormalization::Mode::PRINCIPAL_FRAME : InputNormalization::Mode::CENTROID_RMS;
  if (!parseSubsampling (subsampling, options.augmentation.subsampling)) {
    print_error ("unknown subsampling '%s' (random, farthest or surface)\n", subsampling.c_str ());
    return 1;
  }
  if (!parseMirrorTruth (mirror_truth, options.augmentation.mirror_truth)) {
    print_error ("unknown mirror_truth '%s' (symmetry or nearest)\n", mirror_truth.c_str ());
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
      !program::readOption (argc, argv, "-mirror", 0.0, options.augmentation.mirror) ||
      !program::readOption (argc, argv, "-partial", 0.0, 1.0, options.augmentation.partial) ||
      !program::readOption (argc, argv, "-uneven", 0.0, options.augmentation.uneven) ||
      !program::readOption (argc, argv, "-turn", 0.0, options.loss.turn_weight) ||
      !program::readOption (argc, argv, "-turn_margin", 0.0, options.loss.turn_margin) ||
      !program::readOption (argc, argv, "-local_radius", 0.0f, 1e6f, settings.config.local_radius))
    return 1;
  int iterations = 10000, comm_rows = 256, validate_every = 250, checkpoint_every = 100, seed = 1;
  if (!program::readOption (argc, argv, "-minutes", 0.0, run.minutes) ||
      !program::readOption (argc, argv, "-memory_limit", 0.0, settings.memory_limit) ||
      !program::readOption (argc, argv, "-k", 1, settings.config.embedding_size) ||
      !program::readOption (argc, argv, "-pairs", 1, options.pairs) ||
      !program::readOption (argc, argv, "-points", 2, options.points) ||
      !program::readOption (argc, argv, "-iterations", 1, iterations) ||
      !program::readOption (argc, argv, "-comm_rows", 1, comm_rows) ||
      !program::readOption (argc, argv, "-validation_shapes", 2, settings.validation_shapes) ||
      !program::readOption (argc, argv, "-validation_pairs", 1, settings.validation_pairs) ||
      !program::readOption (argc, argv, "-validation_rows", 1, settings.validation_rows) ||
      !program::readOption (argc, argv, "-validate_every", 1, validate_every) ||
      !program::readOption (argc, argv, "-checkpoint_every", 1, checkpoint_every) ||
      !program::readOption (argc, argv, "-seed", 0, seed) ||
      !program::readOption (argc, argv, "-threads", 0, options.threads))
    return 1;
  if (schedule != "constant" && schedule != "cosine") {
    print_error ("unknown schedule '%s' (constant or cosine)\n", schedule.c_str ());
    return 1;
  }
  options.cosine_iterations = schedule == "cosine" ? std::uint64_t (iterations) : 0;
  options.loss.comm_rows = comm_rows;
  options.seed = std::uint64_t (seed);
  run.iterations = std::uint64_t (iterations);
  run.validate_every = std::uint64_t (validate_every);
  run.checkpoint_every = std::uint64_t (checkpoint_every);
  run.resume = find_switch (argc, argv, "-resume");
  std::string error;
  if (!options.check (error)) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  // Outputs that cannot be written are found now, not after hours of training.
  for (const std::string& path : {run.output, run.checkpoint, run.log, run.plot_prefix + "_loss.svg"})
    if (!program::checkOutputFolder (path))
      return 1;
  if (!run.check (error)) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  // A resumed run's weights are the checkpoint's; an initial model would be silently ignored.
  if (run.resume && !init_path.empty ()) {
    print_error ("-init starts a run and -resume continues one: give one of them\n");
    return 1;
  }
  if (!init_path.empty () && !(settings.initial = loadModel (init_path, error))) {
    print_error ("-init: %s\n", error.c_str ());
    return 1;
  }
  if (options.loss.turn_weight > 0 && settings.frame != InputNormalization::Mode::PRINCIPAL_FRAME) {
    print_error ("-turn teaches a choice among the turns of the principal frame: it needs -frame principal\n");
    return 1;
  }
  settings.reference_only = find_switch (argc, argv, "-reference_only");
  if (settings.reference_only &&
      (!settings.initial || settings.initial->getNormalization ().mode != InputNormalization::Mode::PRINCIPAL_FRAME)) {
    print_error ("-reference_only remakes the reference of a -init model trained with -frame principal\n");
    return 1;
  }
  return -1;
}

/** \brief The training shapes of every dataset given, and the last validation_shapes of each
 * one's split held out (held_out[d] those of datasets[d]); the timer starts once the datasets
 * are found. Without symmetry, no symmetry file is read.
 */
bool
loadShapes (int argc, char** argv, int validation_shapes, bool symmetry, pcl::console::TicToc& timer,
            std::vector<DatasetDescription>& datasets, std::vector<TrainingShape>& training,
            std::vector<std::vector<DatasetShape>>& held_out)
{
  std::vector<std::string> names;
  std::string error;
  if (!program::readDatasets (argc, argv, {}, names, datasets))
    return false;
  for (DatasetDescription& dataset : datasets) {
    dataset.has_symmetry = dataset.has_symmetry && symmetry;
    if (dataset.train.size () < std::size_t (validation_shapes) + 2) {
      print_error ("%s has %zu training shapes: too few to hold out %d for validation\n", dataset.name.c_str (),
                   dataset.train.size (), validation_shapes);
      return false;
    }
  }
  timer.tic ();
  held_out.assign (datasets.size (), {});
  for (std::size_t d = 0; d < datasets.size (); ++d) {
    const DatasetDescription& dataset = datasets[d];
    for (std::size_t i = 0; i < dataset.train.size (); ++i) {
      DatasetShape shape;
      if (!loadDatasetShape (dataset, dataset.train[i], shape, error)) {
        print_error ("%s\n", error.c_str ());
        return false;
      }
      if (i + std::size_t (validation_shapes) >= dataset.train.size ()) {
        held_out[d].push_back (std::move (shape));
        continue;
      }
      TrainingShape prepared;
      if (!makeTrainingShape (shape, prepared, error)) {
        print_error ("%s: %s\n", shape.name.c_str (), error.c_str ());
        return false;
      }
      prepared.dataset = int (d);
      training.push_back (std::move (prepared));
    }
  }
  return true;
}

/** \brief This process's speed: wall time per iteration, the steps alone, the steps after the first. */
void
printSpeed (const TrainingRun& run, const Trainer& trainer)
{
  const std::uint64_t done = trainer.getIteration () - run.getFirstIteration ();
  if (done == 0)
    return;
  // A process's first step also allocates the step's buffers; the others are what the
  // numeric core's benchmark predicts (it, too, times the steps after a first one).
  char after_first[64] = "";
  if (done > 1)
    std::snprintf (after_first, sizeof after_first, "; after the first step %.3f s",
                   (run.getStepSeconds () - run.getFirstStepSeconds ()) / double (done - 1));
  const double seconds = run.getElapsedSeconds () - run.getSecondsBefore ();
  print_info ("%llu iterations in %.0f s: %.3f s each, the steps alone %.3f s (%.1f GFLOP/s)%s\n",
              (unsigned long long)done, seconds, seconds / double (done), run.getStepSeconds () / double (done),
              trainer.getStepFlops () * double (done) / run.getStepSeconds () * 1e-9, after_first);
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
  Settings settings;
  const int status = readSettings (argc, argv, settings);
  if (status >= 0)
    return status;
  const TrainerOptions& options = settings.trainer;
  pcl::console::TicToc timer;
  std::vector<DatasetDescription> datasets;
  std::vector<TrainingShape> training;
  std::vector<std::vector<DatasetShape>> held_out;
  if (!loadShapes (argc, argv, settings.validation_shapes, options.augmentation.mirror_truth == MirrorTruth::SYMMETRY,
                   timer, datasets, training, held_out))
    return 1;
  const std::size_t training_count = training.size ();
  std::string error;
  Trainer trainer (options, settings.config, trainingNormalization (settings.frame));
  if ((settings.initial && !trainer.setInitialModel (*settings.initial, error)) ||
      !trainer.setShapes (std::move (training), error) ||
      (processes.getSize () > 1 &&
       !trainer.setDataParallel (processes.getRank (), processes.getSize (), processes.getReducer (), error))) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  if (settings.reference_only) {
    if (!saveModel (trainer.getModel (), settings.run.output, error)) {
      print_error ("%s\n", error.c_str ());
      return 1;
    }
    print_info ("wrote %s: the initial model with its reference made from %zu training shapes\n",
                settings.run.output.c_str (), training_count);
    return 0;
  }
  // Nothing of a step is allocated yet: refuse one that would not fit.
  const double gigabyte = 1024.0 * 1024.0 * 1024.0, step_gb = trainer.getStepBytes () / gigabyte;
  if (step_gb > settings.memory_limit) {
    print_error ("%d pairs of %d points need about %.1f GB a step%s, more than the memory limit of %.1f GB "
                 "(-memory_limit): use fewer -points or -pairs\n",
                 options.pairs, options.points, step_gb, processes.getSize () > 1 ? " per process" : "",
                 settings.memory_limit);
    return 1;
  }
  // Each dataset is validated on its own held-out shapes; the run keeps the model of the
  // lowest mean over the datasets.
  std::vector<Validation> validations (datasets.size ());
  for (std::size_t d = 0; d < datasets.size (); ++d) {
    if (!validations[d].setShapes (std::move (held_out[d]), std::size_t (settings.validation_pairs),
                                   std::size_t (settings.validation_rows), options.seed + 3, error)) {
      print_error ("%s: %s\n", datasets[d].name.c_str (), error.c_str ());
      return 1;
    }
    print_info ("%s: %zu training shapes, %zu validation pairs of %zu rows\n", datasets[d].name.c_str (),
                datasets[d].train.size () - std::size_t (settings.validation_shapes), validations[d].getPairCount (),
                validations[d].getRowCount ());
  }
  print_info ("data ready in %.1f s\n", timer.toc () / 1000.0);

  TrainingRun run (trainer, settings.run);
  run.setValidator ([&] (const EmbeddingModel& model, double& value, std::string& reason) {
    double sum = 0.0;
    for (const Validation& validation : validations) {
      double one = 0.0;
      if (!validation.evaluate (model, trainer.getOptions ().threads, one, reason))
        return false;
      sum += one;
    }
    value = sum / double (validations.size ());
    return true;
  });
  run.setProcess (processes.getRank (), [&] (int flags) { return processes.agree (flags); });
  run.setStopRequest ([] { return stop_signal != 0; });
  if (!run.start (error)) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  if (settings.run.resume)
    print_info ("resumed at iteration %llu (best validation %.4f at %llu)\n",
                (unsigned long long)trainer.getIteration (), trainer.getBestError (),
                (unsigned long long)trainer.getBestIteration ());
  print_info ("training %s, %d process%s\n", trainer.getOptions ().describe ().c_str (), processes.getSize (),
              processes.getSize () > 1 ? "es" : "");

  std::signal (SIGINT, onSignal);
  std::signal (SIGTERM, onSignal);
  program::ProgressBar progress (std::size_t (settings.run.iterations), "iterations",
                                 std::size_t (run.getFirstIteration ()), run.getSecondsLeft ());
  while (!run.isDone ()) {
    TrainingRunStep step;
    if (!run.step (step, error)) {
      print_error ("%s\n", error.c_str ());
      return processes.fail ();
    }
    char line[96];
    std::snprintf (line, sizeof line, "loss %.4f, best validation %.4f", step.values.total, trainer.getBestError ());
    if (processes.isMain ())
      progress.update (std::size_t (step.iteration), line);
  }
  if (!run.writeBestModel (error)) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  printSpeed (run, trainer);
  print_info ("best validation error %.4f (x100: %.2f) at iteration %llu; wrote %s\n", trainer.getBestError (),
              100.0 * trainer.getBestError (), (unsigned long long)trainer.getBestIteration (),
              settings.run.output.c_str ());
  if (run.isStopped ()) {
    const int signal = stop_signal ? int (stop_signal) : SIGTERM;  // another process got it
    if (processes.isMain ())
      print_error ("stopped by signal %d at iteration %llu; the checkpoint is written, continue with -resume\n", signal,
                   (unsigned long long)trainer.getIteration ());
    return 128 + signal;
  }
  return 0;
}
