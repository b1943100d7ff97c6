// Trains an embedding model on synthetic articulated figures (SyntheticFigure) in random
// poses: the model installed by default until one trained on real shapes replaces it.
#include "support/options.h"

#include "common/random.h"
#include "support/command_line.h"
#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/embedding_model.h>
#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/training/training_step.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <unistd.h>

using namespace pcl::console;
using namespace pcl::symmatch;

namespace {

struct Options
{
  int points = 1000;  // per cloud and step, in mirror pairs
  int pool = 6000;    // points sampled on the figure once; each step draws from them
  int iterations = 1500;
  int pairs = 8;
  int threads = 2;
  int seed = 1;
  double learning_rate = 1e-3;
  double max_angle = 0.9;
  std::string objective = "sup";
};

void
printUsage (const char* program)
{
  print_info ("Usage: %s [options] <output.model>\n"
              "Trains the embedding network on synthetic figures in random poses.\n"
              "  -points N       points per cloud and step (even; default 1000)\n"
              "  -pool N         points sampled once on the figure (default 6000)\n"
              "  -iterations N   training steps (default 1500)\n"
              "  -pairs N        pairs per step (default 8)\n"
              "  -objective O    nn | nn_nnsym | sup | unsup (default sup)\n"
              "  -lr F           Adam learning rate (default 1e-3)\n"
              "  -max_angle F    largest joint angle change from rest, radians (default 0.9)\n"
              "  -threads N      threads (default 2)\n"
              "  -seed N         seed of initialisation, poses and sampling (default 1)\n"
              "  -h              this help\n",
              program);
}

bool
parseOptions (int argc, char** argv, Options& options, std::string& output)
{
  std::vector<std::string> positional;
  std::string error;
  if (!checkCommandLine (
          argc, argv,
          {"-points", "-pool", "-iterations", "-pairs", "-objective", "-lr", "-max_angle", "-threads", "-seed"},
          {"-h", "--help"}, positional, error)) {
    print_error ("%s\n", error.c_str ());
    return false;
  }
  if (positional.size () != 1) {
    print_error ("expected one output model path, got %zu arguments (-h for help)\n", positional.size ());
    return false;
  }
  output = positional[0];
  // Refuse an output that cannot be written before training, not after it.
  const std::string directory =
      output.find ('/') == std::string::npos ? "." : output.substr (0, output.rfind ('/') + 1);
  if (::access (directory.c_str (), W_OK) != 0) {
    print_error ("cannot write to %s: %s\n", directory.c_str (), std::strerror (errno));
    return false;
  }
  parse_argument (argc, argv, "-objective", options.objective);
  if (!program::readOption (argc, argv, "-points", 2, options.points) ||
      !program::readOption (argc, argv, "-pool", 2, options.pool) ||
      !program::readOption (argc, argv, "-iterations", 1, options.iterations) ||
      !program::readOption (argc, argv, "-pairs", 1, options.pairs) ||
      !program::readOption (argc, argv, "-lr", 0.0, options.learning_rate) ||
      !program::readOption (argc, argv, "-max_angle", 0.0, options.max_angle) ||
      !program::readOption (argc, argv, "-threads", 1, options.threads) ||
      !program::readOption (argc, argv, "-seed", 0, options.seed))
    return false;
  if (options.points < 2 || options.points % 2 != 0 || options.pool < options.points || options.iterations < 1 ||
      options.pairs < 1 || options.threads < 1 || !(options.learning_rate > 0) || !(options.max_angle >= 0)) {
    print_error ("bad option value: need an even -points >= 2, -pool >= -points, positive -iterations, "
                 "-pairs, -threads and -lr, and -max_angle >= 0\n");
    return false;
  }
  return true;
}

}  // namespace

int
main (int argc, char** argv)
{
  if (find_switch (argc, argv, "-h") || find_switch (argc, argv, "--help")) {
    printUsage (argv[0]);
    return 0;
  }
  Options options;
  std::string output;
  if (!parseOptions (argc, argv, options, output))
    return 1;
  LossOptions loss;
  if (!parseObjective (options.objective, loss.objective)) {
    print_error ("unknown objective '%s' (nn, nn_nnsym, sup or unsup)\n", options.objective.c_str ());
    return 1;
  }
  loss.gamma = defaultGamma (loss.objective);

  const SyntheticFigure figure (FigureProportions (), std::size_t (options.pool), std::uint64_t (options.seed));
  const std::vector<int>& symmetry = figure.getSymmetry ();
  // Steps draw whole mirror pairs, so every drawn point's symmetric point is drawn too.
  std::vector<int> pair_starts;
  for (int i = 0; i < options.pool; ++i)
    if (symmetry[i] > i)
      pair_starts.push_back (i);
  if (int (pair_starts.size ()) < options.points / 2) {
    print_error ("the pool has only %zu mirror pairs; use a larger -pool\n", pair_starts.size ());
    return 1;
  }

  // The network sees clouds at the figure's own scale (about 1 unit tall, like FAUST-R).
  InputNormalization normalization;
  {
    const Eigen::MatrixXf rest = figure.computePoints (FigurePose ());
    const Eigen::MatrixXf centred = rest.rowwise () - rest.colwise ().mean ();
    normalization.target_rms = std::sqrt (centred.squaredNorm () / float (rest.rows ()));
  }
  EmbeddingModel model (PointNetConfig (), normalization);
  PointNet<float>& network = model.getNetwork ();
  network.initialize (std::uint64_t (options.seed));
  network.setNumberOfThreads (options.threads);
  TrainingStep<float> step (network, loss, std::uint64_t (options.seed) + 1);
  Adam<float>::Options adam_options;
  adam_options.learning_rate = options.learning_rate;
  Adam<float> adam (network.getParameters ().size (), adam_options);
  Random random (std::uint64_t (options.seed) + 2);

  print_info ("training %s on synthetic figures: %d iterations of %d pairs x %d points, %d threads\n",
              objectiveName (loss.objective), options.iterations, options.pairs, options.points, options.threads);
  const int half = options.points / 2;
  const auto start = std::chrono::steady_clock::now ();
  double recent = 0;
  for (int it = 1; it <= options.iterations; ++it) {
    std::vector<TrainingPair<float>> batch (std::size_t (options.pairs));
    for (auto& pair : batch) {
      const std::vector<int> drawn = random.sampleWithoutReplacement (int (pair_starts.size ()), half);
      std::vector<int> subset;
      std::vector<int> position (std::size_t (options.pool), -1);
      for (int d : drawn)
        for (int p : {pair_starts[d], symmetry[pair_starts[d]]}) {
          position[p] = int (subset.size ());
          subset.push_back (p);
        }
      const auto cloud = [&] {
        const Eigen::MatrixXf all =
            figure.computePoints (FigurePose::randomPose (random.next (), float (options.max_angle)));
        Eigen::MatrixXf chosen (subset.size (), 3), normalized;
        for (std::size_t k = 0; k < subset.size (); ++k)
          chosen.row (k) = all.row (subset[k]);
        normalization.apply (chosen, normalized);
        return normalized;
      };
      pair.x = cloud ();
      pair.y = cloud ();
      pair.map_xy.resize (subset.size ());
      pair.sym_x.resize (subset.size ());
      for (std::size_t k = 0; k < subset.size (); ++k) {
        pair.map_xy[k] = int (k);  // the same body point in both poses
        pair.sym_x[k] = position[symmetry[subset[k]]];
      }
      pair.sym_y = pair.sym_x;
    }
    LossValues values;
    if (!step.step (batch, adam, values)) {
      print_error ("training step %d failed\n", it);
      return 1;
    }
    recent += values.total;
    if (it % 25 == 0 || it == options.iterations) {
      const double seconds = std::chrono::duration<double> (std::chrono::steady_clock::now () - start).count ();
      const double rate = it / seconds;
      print_info ("iteration %5d/%d  loss %.4f  %.2f it/s  ETA %.0f s\n", it, options.iterations,
                  recent / (it % 25 == 0 ? 25 : it % 25), rate, (options.iterations - it) / rate);
      std::fflush (stdout);
      recent = 0;
    }
  }
  std::string error;
  if (!saveModel (model, output, error)) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  print_info ("wrote %s\n", output.c_str ());
  return 0;
}
