// Speed of the numeric core: inference, the supervised and unsupervised training steps, and
// the large float matrix product they are measured against, all in one process.
//
//   build/bench/bench_core --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//
// Each benchmark reports GFLOP/s (counted matrix-product flops per second) and vs_gemm, its
// rate as a fraction of the 2000^3 float product's rate measured at start-up.
#include <pcl/symmatch/embedding_model.h>
#include <pcl/symmatch/gemm.h>
#include <pcl/symmatch/training_step.h>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>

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

/** \brief Inference on one cloud of range (0) points in chunks of range (1) (PointNet::embed):
 * a chunk of the whole cloud is one pass, smaller chunks compute the per-point MLP twice.
 */
void
BM_Inference (benchmark::State& state)
{
  const int points = int (state.range (0));
  EmbeddingModel model;
  model.getNetwork ().initialize (3);
  model.getNetwork ().setInferenceChunk (std::size_t (state.range (1)));
  Random random (3);
  const Eigen::MatrixXf cloud = randomCloud (points, random);
  Eigen::MatrixXf embedding;
  for (auto _ : state) {
    if (!model.embed (cloud, embedding, kThreads))
      state.SkipWithError ("embedding failed");
    benchmark::DoNotOptimize (embedding.data ());
  }
  setRates (state, model.getNetwork ().forwardFlops (std::size_t (points), 1));
}

std::vector<TrainingPair<float>>
randomBatch (int pairs, int n, Random& random)
{
  std::vector<TrainingPair<float>> batch (pairs);
  for (auto& pair : batch) {
    pair.x = randomCloud (n, random);
    pair.y = randomCloud (n, random);
    pair.map_xy.resize (n);
    for (int i = 0; i < n; ++i)
      pair.map_xy[i] = int (random.uniformIndex (n));
    // An involution pairing point i with point n - 1 - i.
    pair.sym_x.resize (n);
    for (int i = 0; i < n; ++i)
      pair.sym_x[i] = n - 1 - i;
    pair.sym_y = pair.sym_x;
  }
  return batch;
}

void
trainingStep (benchmark::State& state, Objective objective)
{
  PointNet<float> network;
  network.initialize (4);
  network.setNumberOfThreads (kThreads);
  LossOptions options;
  options.objective = objective;
  options.gamma = defaultGamma (objective);
  TrainingStep<float> step (network, options, 5);
  Adam<float> adam (network.getParameters ().size (), Adam<float>::Options ());
  Random random (6);
  const std::vector<TrainingPair<float>> batch = randomBatch (8, 3000, random);
  LossValues values;
  step.step (batch, adam, values);  // the first step allocates the buffers the others reuse
  for (auto _ : state)
    if (!step.step (batch, adam, values))
      state.SkipWithError ("training step failed");
  setRates (state, step.stepFlops (8, 3000));
  state.counters["loss"] = values.total;
}

void
BM_SupervisedStep (benchmark::State& state)
{
  trainingStep (state, Objective::SUP);
}

void
BM_UnsupervisedStep (benchmark::State& state)
{
  trainingStep (state, Objective::UNSUP);
}

}  // namespace

BENCHMARK (BM_Gemm2000)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_Inference)
    ->Args ({5000, 32768})
    ->Args ({100000, 100000})
    ->Args ({100000, 32768})
    ->Args ({100000, 8192})
    ->Unit (benchmark::kMillisecond)
    ->UseRealTime ();
BENCHMARK (BM_SupervisedStep)->Unit (benchmark::kMillisecond)->UseRealTime ();
BENCHMARK (BM_UnsupervisedStep)->Unit (benchmark::kMillisecond)->UseRealTime ();

int
main (int argc, char** argv)
{
  benchmark::Initialize (&argc, argv);
  gemm_rate = measureGemm (2000, 7);
  std::printf ("reference: 2000^3 float product, %d threads, median of 7: %.1f GFLOP/s\n", kThreads, gemm_rate * 1e-9);
  benchmark::RunSpecifiedBenchmarks ();
  benchmark::Shutdown ();
  return 0;
}
