// Speed of the numeric core: inference, the first layer's local support, the supervised and
// unsupervised training steps, the drawing of a training batch, and the large float matrix
// product they are measured against (with the products of one block of inference), and how
// inference and a supervised step scale with points and threads, all in one process.
//
//   build/bench/bench_core --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
//
// The steps train on batches drawn from a synthetic figure as the training app draws them from
// a dataset, so that a training run's iteration takes BM_DrawBatch plus its objective's step.
// Each benchmark but BM_DrawBatch reports GFLOP/s (counted matrix-product flops per second)
// and vs_gemm, its rate as a fraction of the 2000^3 float product's rate measured at start-up.
#include "common/random.h"
#include "kernels/gemm.h"
#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/embedding_model.h>
#include <pcl/symmatch/nn/local_support.h>
#include <pcl/symmatch/training/training_pair_sampler.h>
#include <pcl/symmatch/training/training_run.h>
#include <pcl/symmatch/training/training_shape.h>
#include <pcl/symmatch/training/training_step.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <numeric>
#include <string>

using namespace pcl::symmatch;

namespace {

constexpr int kThreads = 2;
double gemm_rate = 0;  // flop/s of the reference product

MatrixT<float>
randomCloud (int n, Random& random)
{
  MatrixT<float> p (n, 3);
  for (int i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c)
      p (i, c) = float (random.uniform (-1, 1));
  return p;
}

MatrixT<float>
randomSquare (int size, Random& random)
{
  return MatrixT<float>::NullaryExpr (size, size, [&] { return float (random.uniform (-1, 1)); });
}

double
measureGemm (int size, int repeats)
{
  Random random (1);
  const MatrixT<float> a = randomSquare (size, random), b = randomSquare (size, random);
  MatrixT<float> c (size, size);
  std::vector<double> rates;
  for (int r = 0; r < repeats; ++r) {
    const auto start = std::chrono::steady_clock::now ();
    multiply (a, b, c, 1.0f, 0.0f, kThreads);
    const double seconds = std::chrono::duration<double> (std::chrono::steady_clock::now () - start).count ();
    rates.push_back (2.0 * size * size * double (size) / seconds);
  }
  std::sort (rates.begin (), rates.end ());
  return rates[rates.size () / 2];
}

void
setRates (benchmark::State& state, double flops)
{
  state.counters["GFLOP/s"] = benchmark::Counter (flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["vs_gemm"] = benchmark::Counter (flops / gemm_rate, benchmark::Counter::kIsIterationInvariantRate);
}

void
BM_Gemm2000 (benchmark::State& state)
{
  Random random (2);
  const MatrixT<float> a = randomSquare (2000, random), b = randomSquare (2000, random);
  MatrixT<float> c (2000, 2000);
  for (auto _ : state) {
    multiply (a, b, c, 1.0f, 0.0f, kThreads);
    benchmark::DoNotOptimize (c.data ());
  }
  setRates (state, 2.0 * 2000.0 * 2000.0 * 2000.0);
}

/** \brief One layer's product for a block of inference's (512 points, range (0) features in,
 * range (1) out), on one thread as each block is computed: the shapes inference is made of.
 */
void
BM_GemmBlock (benchmark::State& state)
{
  const int in = int (state.range (0)), out = int (state.range (1));
  Random random (3);
  const MatrixT<float> x = MatrixT<float>::NullaryExpr (512, in, [&] { return float (random.uniform (-1, 1)); });
  const MatrixT<float> w = MatrixT<float>::NullaryExpr (out, in, [&] { return float (random.uniform (-1, 1)); });
  MatrixT<float> z (512, out);
  for (auto _ : state) {
    multiply (x, w.transpose (), z, 1.0f, 0.0f, 1);
    benchmark::DoNotOptimize (z.data ());
  }
  setRates (state, 2.0 * 512.0 * in * out);
}

/** \brief Times model.embed of cloud on threads threads and reports its rates. */
void
timeEmbedding (benchmark::State& state, const EmbeddingModel& model, const Eigen::MatrixXf& cloud,
               int threads = kThreads)
{
  Eigen::MatrixXf embedding;
  for (auto _ : state) {
    if (!model.embed (cloud, embedding, threads))
      state.SkipWithError ("embedding failed");
    benchmark::DoNotOptimize (embedding.data ());
  }
  setRates (state, model.getNetwork ().forwardFlops (std::size_t (cloud.rows ()), 1));
}

/** \brief Times the default network (seeded) on one random cloud of n points, in blocks of
 * block points, on threads threads.
 */
void
timeRandomCloud (benchmark::State& state, int n, std::size_t block, int threads)
{
  EmbeddingModel model;
  model.getNetwork ().initialize (3);
  model.getNetwork ().setInferenceChunk (block);
  Random random (3);
  timeEmbedding (state, model, randomCloud (n, random), threads);
}

/** \brief Inference on one cloud of range (0) points in blocks of range (1) (PointNet::embed):
 * a block of the whole cloud is one pass on one thread, smaller blocks are shared among the
 * threads and compute the per-point MLP twice.
 */
void
BM_Inference (benchmark::State& state)
{
  timeRandomCloud (state, int (state.range (0)), std::size_t (state.range (1)), kThreads);
}

/** \brief Inference on one cloud of range (0) points on range (1) threads, in the default
 * blocks: how inference scales.
 */
void
BM_InferenceScaling (benchmark::State& state)
{
  timeRandomCloud (state, int (state.range (0)), PointNet<float> ().getInferenceChunk (), int (state.range (1)));
}

/** \brief Inference on a synthetic figure of range (0) points, in the training frame's scale,
 * without (range (1) = 0) and with local support of radius range (1) / 1000: what the local
 * support costs on a body's surface, where a ball of radius 0.1 holds about 230 of the 5000 points.
 */
void
BM_InferenceOnFigure (benchmark::State& state)
{
  PointNetConfig config;
  config.local_radius = float (state.range (1)) / 1000.0f;
  InputNormalization normalization;
  normalization.target_rms = kTrainingTargetRms;
  EmbeddingModel model (config, normalization);
  model.getNetwork ().initialize (3);
  const Eigen::MatrixXf cloud =
      SyntheticFigure (FigureProportions (), int (state.range (0)), 3).computePoints (FigurePose ());
  timeEmbedding (state, model, cloud);
}

/** \brief The first layer's local support alone, on BM_InferenceOnFigure's 5000-point figure in
 * the training frame's scale (radius 0.1, 64 directions): as inference computes it (range (0)
 * = 0) and as training does, with the point that won each maximum (1).
 */
void
BM_LocalSupport (benchmark::State& state)
{
  InputNormalization normalization;
  normalization.target_rms = kTrainingTargetRms;
  const Eigen::MatrixXf figure = SyntheticFigure (FigureProportions (), 5000, 3).computePoints (FigurePose ());
  std::vector<InputTransform> candidates;
  if (!normalization.candidates (figure, candidates)) {
    state.SkipWithError ("the figure cannot be normalised");
    return;
  }
  const MatrixT<float> points = candidates.front ().apply (figure);
  Random random (7);
  const RowMatrixT<float> directions =
      RowMatrixT<float>::NullaryExpr (64, 3, [&] { return float (random.uniform (-1, 1)); });
  MatrixT<float> support;
  Eigen::MatrixXi argmax;
  for (auto _ : state) {
    localSupport (points, {0, int (points.rows ())}, 0.1f,
                  Eigen::Map<const RowMatrixT<float>> (directions.data (), 64, 3), support,
                  state.range (0) ? &argmax : nullptr, kThreads);
    benchmark::DoNotOptimize (support.data ());
  }
}

/** \brief Training shapes as the training app prepares them: a synthetic figure of 5000
 * points in random poses, with its mirror symmetry, which scatters the rows and columns that
 * the commutativity loss gathers as a body's symmetry does.
 */
std::vector<TrainingShape>
figureShapes (int count, int vertices = 5000)
{
  const SyntheticFigure figure (FigureProportions (), vertices, 3);
  std::vector<TrainingShape> shapes (count);
  for (int s = 0; s < count; ++s) {
    DatasetShape shape;
    shape.name = "pose" + std::to_string (s);
    const Eigen::MatrixXf points = figure.computePoints (FigurePose::randomPose (std::uint64_t (s + 1), 0.6f));
    for (Eigen::Index i = 0; i < points.rows (); ++i)
      shape.vertices.push_back (pcl::PointXYZ (points (i, 0), points (i, 1), points (i, 2)));
    shape.rows.resize (shape.vertices.size ());
    std::iota (shape.rows.begin (), shape.rows.end (), 0);
    shape.symmetry_rows = figure.getSymmetry ();
    std::string error;
    if (!makeTrainingShape (shape, shapes[s], error)) {
      std::fprintf (stderr, "%s\n", error.c_str ());
      std::exit (1);
    }
  }
  return shapes;
}

/** \brief A batch of pairs of n points drawn from shapes, as a training step draws them. */
std::vector<TrainingPair<float>>
drawBatch (const std::vector<TrainingShape>& shapes, int pairs, int n, Random& random)
{
  std::vector<TrainingPair<float>> batch (pairs);
  for (auto& pair : batch) {
    const std::size_t x = random.uniformIndex (shapes.size ());
    std::size_t y = random.uniformIndex (shapes.size () - 1);
    y += y >= x;
    std::string error;
    if (!makeTrainingPair (shapes[x], shapes[y], n, AugmentationOptions (), InputNormalization (), true, random, pair,
                           error)) {
      std::fprintf (stderr, "%s\n", error.c_str ());
      std::exit (1);
    }
  }
  return batch;
}

/** \brief Drawing one batch of 8 pairs of 3000 points: the part of a training iteration that
 * is not the step.
 */
void
BM_DrawBatch (benchmark::State& state)
{
  const std::vector<TrainingShape> shapes = figureShapes (8);
  Random random (6);
  for (auto _ : state)
    benchmark::DoNotOptimize (drawBatch (shapes, 8, 3000, random).data ());
}

/** \brief Steps of objective on 8 pairs of n points each, on threads threads; reports the rates
 * and the memory a step is estimated to hold (GB, TrainingStep::stepBytes).
 */
void
trainingStep (benchmark::State& state, Objective objective, int n, int threads)
{
  PointNet<float> network;
  network.initialize (4);
  network.setNumberOfThreads (threads);
  LossOptions options;
  options.objective = objective;
  options.gamma = defaultGamma (objective);
  TrainingStep<float> step (network, options, 5);
  Adam<float> adam (network.getParameters ().size (), Adam<float>::Options ());
  Random random (6);
  // A new batch each step, as in training; drawn beforehand, since BM_DrawBatch times that.
  const std::vector<TrainingShape> shapes = figureShapes (8, std::max (5000, n));
  std::vector<std::vector<TrainingPair<float>>> batches;
  for (int b = 0; b < 4; ++b)
    batches.push_back (drawBatch (shapes, 8, n, random));
  LossValues values;
  step.step (batches[0], adam, values);  // the first step allocates the buffers the others reuse
  std::size_t next = 1;
  for (auto _ : state)
    if (!step.step (batches[next++ % batches.size ()], adam, values))
      state.SkipWithError ("training step failed");
  setRates (state, step.stepFlops (8, std::size_t (n)));
  state.counters["loss"] = values.total;
  state.counters["GB"] = step.stepBytes (8, std::size_t (n)) * 1e-9;
}

void
BM_SupervisedStep (benchmark::State& state)
{
  trainingStep (state, Objective::SUP, 3000, kThreads);
}

void
BM_UnsupervisedStep (benchmark::State& state)
{
  trainingStep (state, Objective::UNSUP, 3000, kThreads);
}

/** \brief Supervised steps on 8 pairs of range (0) points on range (1) threads: how training
 * scales.
 */
void
BM_SupervisedStepScaling (benchmark::State& state)
{
  trainingStep (state, Objective::SUP, int (state.range (0)), int (state.range (1)));
}

}  // namespace

BENCHMARK (BM_Gemm2000)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_GemmBlock)
    ->Args ({3, 64})
    ->Args ({64, 64})
    ->Args ({128, 1024})
    ->Args ({1024, 512})
    ->Args ({256, 20})
    ->UseRealTime ();
BENCHMARK (BM_Inference)
    ->Args ({5000, 512})
    ->Args ({5000, 2500})
    ->Args ({5000, 5000})
    ->Args ({100000, 512})
    ->Args ({100000, 8192})
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime ();
BENCHMARK (BM_InferenceOnFigure)->Args ({5000, 0})->Args ({5000, 100})->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_LocalSupport)->Arg (0)->Arg (1)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_DrawBatch)->Unit (benchmark::kMillisecond)->UseRealTime ();
// Left to itself the library would time one step per repetition; this machine's speed drifts
// over minutes, so a repetition averages 10 steps, as a training run's figure averages many.
BENCHMARK (BM_SupervisedStep)->Unit (benchmark::kMillisecond)->UseRealTime ()->Iterations (10);
BENCHMARK (BM_UnsupervisedStep)->Unit (benchmark::kMillisecond)->UseRealTime ()->Iterations (10);
// How time goes with the point count and the threads (doc/benchmarks.md, "Scaling").
BENCHMARK (BM_InferenceScaling)
    ->ArgsProduct ({{1000, 5000, 20000, 100000}, {1, 2}})
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime ();
BENCHMARK (BM_SupervisedStepScaling)
    ->ArgsProduct ({{1000, 3000, 10000}, {1, 2}})
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime ()
    ->Iterations (3);

int
main (int argc, char** argv)
{
  benchmark::Initialize (&argc, argv);
  gemm_rate = measureGemm (2000, 7);
  std::printf ("products: %s\nreference: 2000^3 float product, %d threads, median of 7: %.1f GFLOP/s\n", gemmBackend (),
               kThreads, gemm_rate * 1e-9);
  benchmark::RunSpecifiedBenchmarks ();
  benchmark::Shutdown ();
  return 0;
}
