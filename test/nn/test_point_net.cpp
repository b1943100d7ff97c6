#include "support/gradient_check.h"

#include "common/random.h"
#include <pcl/symmatch/nn/point_net.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>

using namespace pcl::symmatch;
using pcl::symmatch::test::expectGradientMatches;
using pcl::symmatch::test::randomMatrix;

namespace {

PointNetConfig
smallConfig (float local_radius = 0.0f)
{
  PointNetConfig config{{6, 8}, {5}, {7, 6}, 4};
  config.local_radius = local_radius;
  return config;
}

template <typename Scalar>
double
projectedLoss (PointNet<Scalar>& net, const MatrixT<Scalar>& points, const std::vector<int>& offsets,
               const MatrixT<Scalar>& weights)
{
  typename PointNet<Scalar>::Tape tape;
  EXPECT_TRUE (net.forward (points, offsets, tape));
  return double ((tape.embedding.array () * weights.array ()).sum ());
}

// Sets the running statistics to those of one training pass over the batch (biased), so
// that inference sees realistic statistics: every unit active on some points. The pass is
// left in tape.
void
useBatchStatistics (PointNet<double>& net, const MatrixT<double>& points, const std::vector<int>& offsets,
                    typename PointNet<double>::Tape& tape)
{
  ASSERT_TRUE (net.forward (points, offsets, tape));
  std::vector<double>& buffers = net.getBuffers ();
  std::size_t at = 0;
  for (const auto* layers : {&tape.point_layers, &tape.global_layers, &tape.head_layers})
    for (const auto& cache : *layers) {
      for (Eigen::Index c = 0; c < cache.mean.size (); ++c) {
        buffers[at + c] = cache.mean[c];
        buffers[at + cache.mean.size () + c] = cache.var[c];
      }
      at += 2 * cache.mean.size ();
    }
  ASSERT_EQ (at, buffers.size ());
}

}  // namespace

TEST (PointNet, ParameterLayoutAndInitialisation)
{
  const PointNetConfig config;  // the default architecture
  PointNet<float> net (config);
  // Linear weights + biases of every layer, plus BN scale and shift of every hidden layer.
  std::size_t expected = 0, buffers = 0;
  int in = 3;
  const auto hidden = [&] (int out) {
    expected += std::size_t (in) * out + 3 * out;
    buffers += 2 * out;
    in = out;
  };
  for (int w : config.point_widths)
    hidden (w);
  const int local = in;
  for (int w : config.global_widths)
    hidden (w);
  in += local;
  for (int w : config.head_widths)
    hidden (w);
  expected += std::size_t (in) * config.embedding_size + config.embedding_size;
  EXPECT_EQ (net.getParameters ().size (), expected);
  EXPECT_EQ (net.getBuffers ().size (), buffers);

  net.initialize (7);
  // First layer: fan_in 3, weights and biases in +-1/sqrt(3), spread like a uniform.
  const float bound = 1.0f / std::sqrt (3.0f);
  double sum_sq = 0;
  for (int i = 0; i < 64 * 3; ++i) {
    EXPECT_LE (std::abs (net.getParameters ()[i]), bound);
    sum_sq += net.getParameters ()[i] * net.getParameters ()[i];
  }
  EXPECT_NEAR (std::sqrt (sum_sq / (64 * 3)), bound / std::sqrt (3.0), 0.05);
  // BN of the first layer: scale 1, shift 0; running mean 0, variance 1.
  for (int i = 0; i < 64; ++i) {
    EXPECT_EQ (net.getParameters ()[64 * 3 + 64 + i], 1.0f);
    EXPECT_EQ (net.getParameters ()[64 * 3 + 128 + i], 0.0f);
    EXPECT_EQ (net.getBuffers ()[i], 0.0f);
    EXPECT_EQ (net.getBuffers ()[64 + i], 1.0f);
  }
  PointNet<float> same (config), other (config);
  same.initialize (7);
  other.initialize (8);
  EXPECT_EQ (same.getParameters (), net.getParameters ());
  EXPECT_NE (other.getParameters (), net.getParameters ());
}

TEST (PointNet, ParameterGradientsMatchFiniteDifferences)
{
  // Without and with local support (a radius that gives each point about 9 neighbours).
  for (const float radius : {0.0f, 0.9f}) {
    PointNet<double> net (smallConfig (radius));
    net.initialize (3);
    Random random (11);
    const std::vector<int> offsets{0, 9, 16, 24};
    const MatrixT<double> points = randomMatrix<MatrixT<double>> (24, 3, random);
    const MatrixT<double> weights = randomMatrix<MatrixT<double>> (24, 4, random);
    typename PointNet<double>::Tape tape;
    ASSERT_TRUE (net.forward (points, offsets, tape));
    net.zeroGradients ();
    MatrixT<double> d_points;
    net.backward (tape, weights, &d_points);
    const std::vector<double> analytic = net.getGradients ();
    expectGradientMatches (
        net.getParameters ().data (), net.getParameters ().size (),
        [&] { return projectedLoss (net, points, offsets, weights); }, analytic.data ());

    MatrixT<double> x = points;
    expectGradientMatches (
        x.data (), x.size (), [&] { return projectedLoss (net, x, offsets, weights); }, d_points.data ());
  }
}

TEST (PointNet, NetworkWithoutGlobalLayers)
{
  PointNetConfig config = smallConfig ();
  config.global_widths.clear ();
  PointNet<double> net (config);
  net.initialize (5);
  Random random (12);
  const std::vector<int> offsets{0, 10};
  const MatrixT<double> points = randomMatrix<MatrixT<double>> (10, 3, random);
  const MatrixT<double> weights = randomMatrix<MatrixT<double>> (10, 4, random);
  typename PointNet<double>::Tape tape;
  ASSERT_TRUE (net.forward (points, offsets, tape));  // one cloud is enough without global batch norm
  net.zeroGradients ();
  net.backward (tape, weights);
  const std::vector<double> analytic = net.getGradients ();
  expectGradientMatches (
      net.getParameters ().data (), net.getParameters ().size (),
      [&] { return projectedLoss (net, points, offsets, weights); }, analytic.data ());
}

TEST (PointNet, InferenceMatchesTrainingWithTheSameStatistics)
{
  // With the running statistics set to one batch's (biased) statistics, inference on each
  // cloud alone must reproduce that cloud's rows of the training pass: the two modes share
  // one implementation and differ only in where the statistics come from.
  for (const float radius : {0.0f, 0.9f}) {
    PointNet<double> net (smallConfig (radius));
    net.initialize (9);
    Random random (13);
    const std::vector<int> offsets{0, 8, 20};
    const MatrixT<double> points = randomMatrix<MatrixT<double>> (20, 3, random);
    typename PointNet<double>::Tape tape;
    useBatchStatistics (net, points, offsets, tape);
    for (int b = 0; b < 2; ++b) {
      MatrixT<double> embedding;
      ASSERT_TRUE (net.embed (points.middleRows (offsets[b], offsets[b + 1] - offsets[b]), embedding));
      EXPECT_LT ((embedding - tape.embedding.middleRows (offsets[b], offsets[b + 1] - offsets[b])).norm (), 1e-12)
          << radius;
    }
  }
}

TEST (PointNet, ChunkedInferenceEqualsWholeCloudInference)
{
  // A chunk's local support is of neighbourhoods in the whole cloud, across chunks.
  for (const bool with_global : {true, false})
    for (const float radius : {0.0f, 0.7f}) {
      PointNetConfig config = smallConfig (radius);
      if (!with_global)
        config.global_widths.clear ();
      PointNet<double> net (config);
      net.initialize (21);
      Random random (22);
      const MatrixT<double> points = randomMatrix<MatrixT<double>> (53, 3, random);
      typename PointNet<double>::Tape tape;
      useBatchStatistics (net, points, {0, 20, 53}, tape);
      MatrixT<double> whole;
      ASSERT_EQ (net.getInferenceChunk (), std::size_t (512));
      ASSERT_TRUE (net.embed (points, whole, 2));  // one block
      ASSERT_GT ((whole.rowwise () - whole.row (0)).cwiseAbs ().maxCoeff (), 1e-3) << "every point embeds alike";
      for (const std::size_t chunk : {1, 7, 52, 53}) {
        net.setInferenceChunk (chunk);
        MatrixT<double> chunked;
        ASSERT_TRUE (net.embed (points, chunked, 2));
        ASSERT_EQ (chunked.rows (), 53);
        EXPECT_LT ((chunked - whole).cwiseAbs ().maxCoeff (), 1e-12)
            << "chunk " << chunk << ", global " << with_global << ", radius " << radius;
        // Each block is one thread's: the same bits on any thread count.
        for (const int threads : {1, 3}) {
          MatrixT<double> other;
          ASSERT_TRUE (net.embed (points, other, threads));
          EXPECT_EQ (other, chunked) << "chunk " << chunk << ", " << threads << " threads, global " << with_global
                                     << ", radius " << radius;
        }
      }
      // The pooling spans the chunks: a chunk embedded on its own sees another global feature.
      net.setInferenceChunk (512);
      MatrixT<double> alone;
      ASSERT_TRUE (net.embed (points.topRows (7), alone, 2));
      EXPECT_GT ((alone - whole.topRows (7)).cwiseAbs ().maxCoeff (), 1e-6);
    }
}

TEST (PointNet, GrowsLocalSupportFromANetworkWithout)
{
  PointNet<double> plain (smallConfig ());
  plain.initialize (31);
  Random random (32);
  const MatrixT<double> points = randomMatrix<MatrixT<double>> (30, 3, random);
  typename PointNet<double>::Tape tape;
  useBatchStatistics (plain, points, {0, 12, 30}, tape);
  MatrixT<double> before;
  ASSERT_TRUE (plain.embed (points, before));

  PointNet<double> grown (smallConfig (0.7f));
  grown.initialize (33);
  const std::vector<double> directions (grown.getParameters ().begin () + plain.getParameters ().size (),
                                        grown.getParameters ().end ());
  ASSERT_EQ (directions.size (), std::size_t (3 * 6));
  // At scale 0 every support is 0: the same function; at a small scale, nearly it.
  ASSERT_TRUE (grown.growFrom (plain, 0.0));
  MatrixT<double> after;
  ASSERT_TRUE (grown.embed (points, after));
  EXPECT_LT ((after - before).cwiseAbs ().maxCoeff (), 1e-15);
  grown.initialize (33);
  ASSERT_TRUE (grown.growFrom (plain, 0.01));
  EXPECT_TRUE (
      std::equal (plain.getParameters ().begin (), plain.getParameters ().end (), grown.getParameters ().begin ()));
  EXPECT_EQ (grown.getBuffers (), plain.getBuffers ());
  for (std::size_t i = 0; i < directions.size (); ++i)
    EXPECT_EQ (grown.getParameters ()[plain.getParameters ().size () + i], 0.01 * directions[i]);
  ASSERT_TRUE (grown.embed (points, after));
  const double change = (after - before).cwiseAbs ().maxCoeff ();
  EXPECT_GT (change, 0.0);
  EXPECT_LT (change, 0.05);

  // Only a network without local support, and otherwise the same, can grow one.
  PointNetConfig other = smallConfig ();
  other.embedding_size = 5;
  EXPECT_FALSE (grown.growFrom (PointNet<double> (other), 0.01));
  EXPECT_FALSE (grown.growFrom (grown, 0.01));
  EXPECT_FALSE (plain.growFrom (plain, 0.01));
}

TEST (PointNet, BatchInferenceEqualsCloudByCloudInference)
{
  PointNet<double> net (smallConfig ());
  net.initialize (23);
  Random random (24);
  const std::vector<int> offsets{0, 5, 17, 40};
  const MatrixT<double> points = randomMatrix<MatrixT<double>> (40, 3, random);
  typename PointNet<double>::Tape tape;
  useBatchStatistics (net, points, offsets, tape);
  // In one pass and, past the chunk, cloud by cloud: each cloud pooled on its own either way.
  for (const std::size_t chunk : {std::size_t (1) << 15, std::size_t (6)}) {
    net.setInferenceChunk (chunk);
    MatrixT<double> batch;
    ASSERT_TRUE (net.embed (points, offsets, batch, 2));
    ASSERT_EQ (batch.rows (), 40);
    for (std::size_t b = 0; b + 1 < offsets.size (); ++b) {
      MatrixT<double> alone;
      const int size = offsets[b + 1] - offsets[b];
      ASSERT_TRUE (net.embed (points.middleRows (offsets[b], size), alone, 2));
      EXPECT_LT ((alone - batch.middleRows (offsets[b], size)).cwiseAbs ().maxCoeff (), 1e-12)
          << "cloud " << b << ", chunk " << chunk;
    }
  }
  MatrixT<double> out;
  EXPECT_FALSE (net.embed (points, {0, 5, 5, 40}, out)) << "an empty cloud";
  EXPECT_FALSE (net.embed (points, {0, 39}, out)) << "offsets that miss a point";
}

TEST (PointNet, EmbeddingIsPermutationEquivariantAndUnitLength)
{
  PointNet<float> net (smallConfig ());
  net.initialize (1);
  Random random (14);
  const MatrixT<float> points = randomMatrix<MatrixT<float>> (50, 3, random);
  MatrixT<float> embedding, reversed_embedding;
  ASSERT_TRUE (net.embed (points, embedding));
  ASSERT_TRUE (net.embed (points.colwise ().reverse (), reversed_embedding));
  EXPECT_LT ((reversed_embedding.colwise ().reverse () - embedding).norm (), 1e-5);
  for (int i = 0; i < 50; ++i)
    EXPECT_NEAR (embedding.row (i).norm (), 1.0f, 1e-5);
}

namespace {

template <typename Scalar>
std::vector<Scalar>
trainingPass (int threads)
{
  PointNet<Scalar> net;  // the default architecture, where the products are multi-threaded
  net.initialize (21);
  net.setNumberOfThreads (threads);
  Random random (22);
  const std::vector<int> offsets{0, 300, 600};
  const MatrixT<Scalar> points = randomMatrix<MatrixT<Scalar>> (600, 3, random);
  const MatrixT<Scalar> weights = randomMatrix<MatrixT<Scalar>> (600, 20, random);
  typename PointNet<Scalar>::Tape tape;
  EXPECT_TRUE (net.forward (points, offsets, tape));
  net.zeroGradients ();
  net.backward (tape, weights);
  std::vector<Scalar> result = net.getGradients ();
  result.insert (result.end (), net.getBuffers ().begin (), net.getBuffers ().end ());
  return result;
}

}  // namespace

TEST (PointNet, TrainingIsBitIdenticalForASeedAndThreadCount)
{
  const std::vector<float> first = trainingPass<float> (2), second = trainingPass<float> (2);
  ASSERT_EQ (first.size (), second.size ());
  EXPECT_EQ (std::memcmp (first.data (), second.data (), first.size () * sizeof (float)), 0);
}

TEST (PointNet, ThreadCountChangesOnlyRounding)
{
  // In double precision, where rounding is negligible, 1 and 2 threads agree closely: the
  // parallel passes compute the same thing.
  const std::vector<double> serial = trainingPass<double> (1), parallel = trainingPass<double> (2);
  ASSERT_EQ (serial.size (), parallel.size ());
  double diff = 0, norm = 0;
  for (std::size_t i = 0; i < serial.size (); ++i) {
    diff += (serial[i] - parallel[i]) * (serial[i] - parallel[i]);
    norm += serial[i] * serial[i];
  }
  EXPECT_LT (std::sqrt (diff / norm), 1e-10);
}

TEST (PointNet, RejectsBadInput)
{
  PointNet<float> net (smallConfig ());
  typename PointNet<float>::Tape tape;
  MatrixT<float> embedding;
  EXPECT_FALSE (net.embed (MatrixT<float> (0, 3), embedding));
  EXPECT_FALSE (net.embed (MatrixT<float>::Zero (5, 2), embedding));
  MatrixT<float> nan_cloud = MatrixT<float>::Zero (5, 3);
  nan_cloud (2, 1) = std::numeric_limits<float>::quiet_NaN ();
  EXPECT_FALSE (net.embed (nan_cloud, embedding));
  nan_cloud (2, 1) = std::numeric_limits<float>::infinity ();
  EXPECT_FALSE (net.embed (nan_cloud, embedding));
  const MatrixT<float> cloud = MatrixT<float>::Random (10, 3);
  EXPECT_TRUE (net.embed (cloud.topRows (1), embedding));   // a single point is a valid cloud
  EXPECT_FALSE (net.forward (cloud, {0, 10}, tape));        // the global batch norm needs two clouds
  EXPECT_FALSE (net.forward (cloud, {0, 5, 5, 10}, tape));  // an empty cloud
  EXPECT_FALSE (net.forward (cloud, {0, 5, 9}, tape));      // offsets do not cover the points
  EXPECT_FALSE (net.forward (cloud, {0, 7, 5, 10}, tape));
  EXPECT_TRUE (net.forward (cloud, {0, 5, 10}, tape));

  PointNetConfig bad = smallConfig ();
  std::string reason;
  bad.head_widths.clear ();
  EXPECT_FALSE (bad.isValid (reason));
  bad = smallConfig ();
  bad.point_widths[1] = 0;
  EXPECT_FALSE (bad.isValid (reason));
  EXPECT_NE (reason.find ("width"), std::string::npos);
  bad = smallConfig ();
  bad.embedding_size = -1;
  EXPECT_FALSE (bad.isValid (reason));
  EXPECT_TRUE (smallConfig ().isValid (reason));
}

TEST (PointNet, TakesGivenParametersAndKeepsNoGradientsUntilTraining)
{
  PointNet<double> trained (smallConfig (0.7f));
  trained.initialize (41);
  EXPECT_TRUE (trained.getGradients ().empty ());
  const PointNet<double> taken (smallConfig (0.7f), trained.getParameters (), trained.getBuffers ());
  EXPECT_EQ (taken.getParameters (), trained.getParameters ());
  EXPECT_EQ (taken.getBuffers (), trained.getBuffers ());
  EXPECT_TRUE (taken.getGradients ().empty ());
  // Counts of another architecture: the first constructor's network instead.
  std::vector<double> short_parameters = trained.getParameters ();
  short_parameters.pop_back ();
  const PointNet<double> fallback (smallConfig (0.7f), short_parameters, trained.getBuffers ());
  EXPECT_EQ (fallback.getParameters (), PointNet<double> (smallConfig (0.7f)).getParameters ());
  // The first backward pass allocates the gradients, as zeroGradients does.
  Random random (42);
  const MatrixT<double> points = randomMatrix<MatrixT<double>> (12, 3, random);
  typename PointNet<double>::Tape tape;
  ASSERT_TRUE (trained.forward (points, {0, 5, 12}, tape));
  trained.backward (tape, MatrixT<double>::Ones (12, smallConfig ().embedding_size));
  ASSERT_EQ (trained.getGradients ().size (), trained.getParameters ().size ());
  EXPECT_GT (std::abs (trained.getGradients ().front ()) + std::abs (trained.getGradients ().back ()), 0.0);
  trained.zeroGradients ();
  EXPECT_EQ (trained.getGradients (), std::vector<double> (trained.getParameters ().size (), 0.0));
}
