#include "support/gradient_check.h"
#include "support/thread_sum.h"

#include "common/random.h"
#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/nn/input_normalization.h>
#include <pcl/symmatch/nn/losses.h>
#include <pcl/symmatch/nn/principal_frame.h>
#include <pcl/symmatch/nn/soft_map.h>
#include <pcl/symmatch/training/training_step.h>

#include <gtest/gtest.h>

#include <cstring>
#include <thread>

using namespace pcl::symmatch;
using pcl::symmatch::test::expectGradientMatches;
using pcl::symmatch::test::randomMatrix;

namespace {

PointNetConfig
tinyConfig ()
{
  const PointNetConfig config{{5, 6}, {4}, {6}, 3};
  return config;
}

// Two small pairs with arbitrary ground truth: every loss term is exercised, none is zero.
// Partial: some points of the first X have no partner in Y or no symmetric one (-1).
std::vector<TrainingPair<double>>
smallBatch (bool partial = false)
{
  Random random (1);
  std::vector<TrainingPair<double>> batch (2);
  const int sizes[2][2] = {{7, 6}, {5, 8}};
  for (int p = 0; p < 2; ++p) {
    TrainingPair<double>& pair = batch[p];
    const int nx = sizes[p][0], ny = sizes[p][1];
    pair.x = randomMatrix<MatrixT<double>> (nx, 3, random);
    pair.y = randomMatrix<MatrixT<double>> (ny, 3, random);
    for (int i = 0; i < nx; ++i) {
      pair.map_xy.push_back (int (random.uniformIndex (ny)));
      pair.sym_x.push_back (nx - 1 - i);
    }
    for (int i = 0; i < ny; ++i)
      pair.sym_y.push_back (int (random.uniformIndex (ny)));
  }
  if (partial) {
    batch[0].map_xy[1] = -1;
    batch[0].sym_x[2] = batch[0].sym_x[5] = -1;
  }
  return batch;
}

void
checkEndToEndGradient (Objective objective, int comm_rows, MatchLoss match_loss = MatchLoss::POSITION,
                       bool partial = false, double turn_weight = 0.0)
{
  PointNet<double> network (tinyConfig ());
  network.initialize (2);
  LossOptions options;
  options.objective = objective;
  options.match_loss = match_loss;
  options.gamma = 0.7;
  options.comm_rows = comm_rows;
  options.turn_weight = turn_weight;
  options.turn_margin = 3.0;  // more than any tiny network's turns are apart: the term acts
  TrainingStep<double> step (network, options, 3);
  const std::vector<TrainingPair<double>> batch = smallBatch (partial);
  LossValues values;
  // The same rows for every evaluation, so that the sampled loss is one fixed function.
  const auto loss = [&] {
    step.getRandom ().setSeed (4);
    EXPECT_TRUE (step.computeGradients (batch, values));
    return values.total;
  };
  loss ();
  EXPECT_GT (values.nn, 0);
  if (objective != Objective::NN)
    EXPECT_GT (values.regularizer, 0);
  if (turn_weight > 0)
    EXPECT_GT (values.turn, 0);
  const std::vector<double> analytic = network.getGradients ();
  expectGradientMatches (network.getParameters ().data (), network.getParameters ().size (), loss, analytic.data ());
}

// The embeddings of one forward pass over the clouds, as a step takes its batch; offsets
// receives where each cloud starts.
MatrixT<double>
forwardClouds (PointNet<double>& network, const std::vector<MatrixT<double>>& clouds, std::vector<int>& offsets)
{
  offsets.assign (1, 0);
  for (const MatrixT<double>& cloud : clouds)
    offsets.push_back (offsets.back () + int (cloud.rows ()));
  MatrixT<double> points (offsets.back (), 3);
  for (std::size_t c = 0; c < clouds.size (); ++c)
    points.middleRows (offsets[c], clouds[c].rows ()) = clouds[c];
  PointNet<double>::Tape tape;
  EXPECT_TRUE (network.forward (points, offsets, tape));
  return tape.embedding;
}

// Mean distance, as a fraction of the figure's height, between each point's predicted
// match and its true match (the identity) under nearest neighbours in embedding space.
double
mapError (const Eigen::MatrixXf& phi_x, const Eigen::MatrixXf& phi_y, const Eigen::MatrixXf& points_y, float height)
{
  double total = 0;
  for (Eigen::Index i = 0; i < phi_x.rows (); ++i) {
    Eigen::Index best;
    (phi_y.rowwise () - phi_x.row (i)).rowwise ().squaredNorm ().minCoeff (&best);
    total += (points_y.row (best) - points_y.row (i)).norm ();
  }
  return total / double (phi_x.rows ()) / height;
}

}  // namespace

TEST (TrainingStep, NnGradientMatchesFiniteDifferences)
{
  checkEndToEndGradient (Objective::NN, 0);
}
TEST (TrainingStep, NnSymGradientMatchesFiniteDifferences)
{
  checkEndToEndGradient (Objective::NN_NNSYM, 0);
}
TEST (TrainingStep, SupervisedGradientMatchesFiniteDifferences)
{
  checkEndToEndGradient (Objective::SUP, 0);
}
TEST (TrainingStep, UnsupervisedGradientMatchesFiniteDifferences)
{
  checkEndToEndGradient (Objective::UNSUP, 0);
}
TEST (TrainingStep, SampledUnsupervisedGradientMatchesFiniteDifferences)
{
  checkEndToEndGradient (Objective::UNSUP, 3);
}
TEST (TrainingStep, LikelihoodSupervisedGradientMatchesFiniteDifferences)
{
  checkEndToEndGradient (Objective::SUP, 0, MatchLoss::LIKELIHOOD);
}
TEST (TrainingStep, LikelihoodNnSymGradientMatchesFiniteDifferences)
{
  checkEndToEndGradient (Objective::NN_NNSYM, 0, MatchLoss::LIKELIHOOD);
}

TEST (TrainingStep, TurnLossGradientMatchesFiniteDifferences)
{
  // With and without flipped copies, which the turned X follows in the batch.
  for (Objective objective : {Objective::SUP, Objective::NN_NNSYM}) {
    SCOPED_TRACE (objectiveName (objective));
    checkEndToEndGradient (objective, 0, MatchLoss::LIKELIHOOD, true, 0.6);
  }
}

TEST (TrainingStep, TheTurnLossSeesXInAnotherTurnOfItsFrame)
{
  // The term is turnLoss of X's embedding, Y's, and X's points turned by one of the 7 turns
  // other than the identity, all from the one forward pass over the whole batch.
  PointNet<double> network (tinyConfig ());
  network.initialize (5);
  const std::vector<TrainingPair<double>> batch = smallBatch ();
  LossOptions options;
  options.turn_weight = 0.5;
  options.turn_margin = 3.0;
  LossValues values;
  ASSERT_TRUE (TrainingStep<double> (network, options, 9).computeGradients (batch, values));
  EXPECT_NEAR (values.total, values.nn + options.gamma * values.regularizer + options.turn_weight * values.turn, 1e-12);
  // Which turn each pair got is the step's to draw; the loss must be that of one of them.
  bool matched = false;
  for (std::size_t t0 = 1; t0 < 8 && !matched; ++t0)
    for (std::size_t t1 = 1; t1 < 8 && !matched; ++t1) {
      std::vector<MatrixT<double>> clouds;
      for (std::size_t p = 0; p < batch.size (); ++p)
        for (const MatrixT<double>& cloud :
             {batch[p].x, batch[p].y,
              MatrixT<double> (batch[p].x * principalFrameTurns ()[p == 0 ? t0 : t1].transpose ())})
          clouds.push_back (cloud);
      std::vector<int> offsets;
      const MatrixT<double> embedding = forwardClouds (network, clouds, offsets);
      const auto rows = [&] (std::size_t c) -> MatrixT<double> {
        return embedding.middleRows (offsets[c], offsets[c + 1] - offsets[c]);
      };
      double expected = 0;
      for (std::size_t p = 0; p < batch.size (); ++p)
        expected +=
            turnLoss (rows (3 * p), rows (3 * p + 2), rows (3 * p + 1), options.turn_margin) / double (batch.size ());
      matched = std::abs (expected - values.turn) < 1e-9 * std::max (1.0, values.turn);
    }
  EXPECT_TRUE (matched) << "turn loss " << values.turn;
}

TEST (TrainingStep, DataParallelGradientsEqualTheWholeBatchGradient)
{
  // Three pairs: process 0 takes the first, process 1 the other two.
  std::vector<TrainingPair<double>> batch = smallBatch ();
  batch.push_back (smallBatch ()[0]);
  batch.back ().x *= 1.5;
  for (Objective objective : {Objective::NN, Objective::NN_NNSYM, Objective::SUP, Objective::UNSUP}) {
    LossOptions options;
    options.objective = objective;
    options.gamma = 0.7;
    options.comm_rows = 3;
    PointNet<double> whole_network (tinyConfig ());
    whole_network.initialize (2);
    TrainingStep<double> whole (whole_network, options, 3);
    LossValues expected;
    ASSERT_TRUE (whole.computeGradients (batch, expected));

    test::ThreadSum<double> sum (2);
    std::vector<PointNet<double>> networks (2, PointNet<double> (tinyConfig ()));
    std::vector<LossValues> values (2);
    std::vector<std::thread> threads;
    for (int rank = 0; rank < 2; ++rank) {
      networks[rank].initialize (2);
      threads.emplace_back ([&, rank] {
        TrainingStep<double> step (networks[rank], options, 3);
        step.setDataParallel (rank == 0 ? 0 : 1, 3, [&sum, rank] (double* v, std::size_t n) { sum.sum (rank, v, n); });
        const std::vector<TrainingPair<double>> share (batch.begin () + (rank == 0 ? 0 : 1),
                                                       batch.begin () + (rank == 0 ? 1 : 3));
        EXPECT_TRUE (step.computeGradients (share, values[rank]));
      });
    }
    for (std::thread& thread : threads)
      thread.join ();
    const std::vector<double>& reference = whole_network.getGradients ();
    double largest = 0.0, worst = 0.0;
    for (std::size_t i = 0; i < reference.size (); ++i) {
      largest = std::max (largest, std::abs (reference[i]));
      worst = std::max (worst, std::abs (networks[0].getGradients ()[i] - reference[i]));
    }
    EXPECT_LT (worst, 1e-12 * largest) << objectiveName (objective);
    EXPECT_EQ (networks[0].getGradients (), networks[1].getGradients ());
    // The batch-norm running statistics are the whole batch's too.
    for (std::size_t i = 0; i < whole_network.getBuffers ().size (); ++i)
      EXPECT_NEAR (networks[1].getBuffers ()[i], whole_network.getBuffers ()[i], 1e-12) << i;
    EXPECT_NEAR (values[0].total, expected.total, 1e-12 * expected.total) << objectiveName (objective);
    EXPECT_EQ (values[0].total, values[1].total);
  }
}

TEST (TrainingStep, TotalsWeighTheTermsAsTheMethodSays)
{
  PointNet<double> network (tinyConfig ());
  network.initialize (5);
  const std::vector<TrainingPair<double>> batch = smallBatch ();
  for (Objective objective : {Objective::NN, Objective::NN_NNSYM, Objective::SUP, Objective::UNSUP}) {
    LossOptions options;
    options.objective = objective;
    options.gamma = defaultGamma (objective);
    options.comm_rows = 0;
    TrainingStep<double> step (network, options);
    LossValues values;
    ASSERT_TRUE (step.computeGradients (batch, values));
    EXPECT_NEAR (values.total, values.nn + options.gamma * values.regularizer, 1e-12);
    if (objective == Objective::NN)
      EXPECT_EQ (values.regularizer, 0.0);
  }
  EXPECT_EQ (defaultGamma (Objective::SUP), 1.0);
  EXPECT_EQ (defaultGamma (Objective::UNSUP), 0.2);
  Objective parsed;
  EXPECT_TRUE (parseObjective ("nn_nnsym", parsed));
  EXPECT_EQ (parsed, Objective::NN_NNSYM);
  EXPECT_FALSE (parseObjective ("supervised", parsed));
  MatchLoss match_loss = MatchLoss::POSITION;
  EXPECT_TRUE (parseMatchLoss ("likelihood", match_loss));
  EXPECT_EQ (match_loss, MatchLoss::LIKELIHOOD);
  EXPECT_STREQ (matchLossName (MatchLoss::POSITION), "position");
  EXPECT_FALSE (parseMatchLoss ("cross_entropy", match_loss));
}

TEST (TrainingStep, TheLikelihoodLossReplacesLnnOnly)
{
  // Same network and batch under either match loss: the regulariser is unchanged, and the
  // first term is the mean over pairs of likelihoodLoss of the pair's soft map, with the
  // embeddings of one forward pass over the whole batch.
  PointNet<double> network (tinyConfig ());
  network.initialize (5);
  const std::vector<TrainingPair<double>> batch = smallBatch ();
  LossOptions options;
  options.objective = Objective::SUP;
  LossValues position, likelihood;
  ASSERT_TRUE (TrainingStep<double> (network, options).computeGradients (batch, position));
  options.match_loss = MatchLoss::LIKELIHOOD;
  ASSERT_TRUE (TrainingStep<double> (network, options).computeGradients (batch, likelihood));
  EXPECT_NEAR (likelihood.regularizer, position.regularizer, 1e-12);

  std::vector<MatrixT<double>> clouds;
  for (const TrainingPair<double>& pair : batch) {
    clouds.push_back (pair.x);
    clouds.push_back (pair.y);
  }
  std::vector<int> offsets;
  const MatrixT<double> embedding = forwardClouds (network, clouds, offsets);
  double expected = 0;
  for (std::size_t p = 0; p < batch.size (); ++p) {
    const MatrixT<double> phi_x = embedding.middleRows (offsets[2 * p], batch[p].x.rows ());
    const MatrixT<double> phi_y = embedding.middleRows (offsets[2 * p + 1], batch[p].y.rows ());
    RowMatrixT<double> s;
    softMap (phi_x, phi_y, options.tau, s);
    expected += likelihoodLoss (s, batch[p].map_xy) / double (batch.size ());
  }
  EXPECT_NEAR (likelihood.nn, expected, 1e-12);
  EXPECT_GT (std::abs (likelihood.nn - position.nn), 0.1);
}

TEST (TrainingStep, PartialPairsGradientsMatchFiniteDifferences)
{
  for (Objective objective : {Objective::NN_NNSYM, Objective::SUP})
    for (MatchLoss loss : {MatchLoss::POSITION, MatchLoss::LIKELIHOOD}) {
      SCOPED_TRACE (std::string (objectiveName (objective)) + " " + matchLossName (loss));
      checkEndToEndGradient (objective, 0, loss, true);
    }
}

TEST (TrainingStep, RejectsMalformedBatches)
{
  PointNet<double> network (tinyConfig ());
  LossOptions options;
  TrainingStep<double> step (network, options);
  LossValues values;
  EXPECT_FALSE (step.computeGradients ({}, values));
  std::vector<TrainingPair<double>> batch = smallBatch ();
  batch[0].map_xy.pop_back ();
  EXPECT_FALSE (step.computeGradients (batch, values));
  batch = smallBatch ();
  batch[1].map_xy[0] = 100;
  EXPECT_FALSE (step.computeGradients (batch, values));
  batch = smallBatch ();
  batch[0].sym_y.clear ();  // the supervised objective needs both symmetries
  EXPECT_FALSE (step.computeGradients (batch, values));
  batch = smallBatch (true);
  EXPECT_TRUE (step.computeGradients (batch, values));
  batch[0].sym_y[0] = -1;  // Y is whole: every point has its symmetric one
  EXPECT_FALSE (step.computeGradients (batch, values));
  batch = smallBatch ();
  batch[0].map_xy[0] = -2;
  EXPECT_FALSE (step.computeGradients (batch, values));
  batch = smallBatch ();
  batch[0].x (1, 1) = std::numeric_limits<double>::quiet_NaN ();
  EXPECT_FALSE (step.computeGradients (batch, values));
  batch = smallBatch ();
  batch[0].y.resize (0, 3);
  EXPECT_FALSE (step.computeGradients (batch, values));
  EXPECT_TRUE (step.computeGradients (smallBatch (), values));

  options.tau = 0;
  TrainingStep<double> bad_tau (network, options);
  EXPECT_FALSE (bad_tau.computeGradients (smallBatch (), values));
}

TEST (TrainingStep, RejectsAShareBeyondItsGlobalBatch)
{
  // Every objective reads its pair's seed from the global batch's list: a share that starts
  // past a batch of its own size is refused, for each of them, rather than read beyond it.
  for (Objective objective : {Objective::NN, Objective::NN_NNSYM, Objective::SUP, Objective::UNSUP}) {
    PointNet<double> network (tinyConfig ());
    LossOptions options;
    options.objective = objective;
    TrainingStep<double> step (network, options);
    step.setDataParallel (1, 0, {});
    LossValues values;
    EXPECT_FALSE (step.computeGradients (smallBatch (), values));
  }
}

TEST (Adam, FollowsPyTorchsUpdate)
{
  // Hand-computed PyTorch steps for one parameter with gradients 0.5 then -1.
  Adam<double>::Options options;
  options.learning_rate = 0.1;
  Adam<double> adam (1, options);
  std::vector<double> p{1.0};
  adam.step (p, {0.5});
  // m = 0.05, v = 0.00025; m_hat / (sqrt(v_hat) + eps) = 0.5 / (0.5 + 1e-8).
  EXPECT_NEAR (p[0], 1.0 - 0.1 * 0.5 / (0.5 + 1e-8), 1e-12);
  const double after_first = p[0];
  adam.step (p, {-1.0});
  const double m = 0.9 * 0.05 + 0.1 * -1.0, v = 0.999 * 0.00025 + 0.001 * 1.0;
  const double c1 = 1 - 0.81, c2 = 1 - 0.999 * 0.999;
  EXPECT_NEAR (p[0], after_first - (0.1 / c1) * m / (std::sqrt (v) / std::sqrt (c2) + 1e-8), 1e-12);
  EXPECT_EQ (adam.getStep (), 2u);
}

TEST (TrainingStep, TrainingIsBitIdenticalForASeedAndThreadCount)
{
  const auto train = [] {
    const PointNetConfig config{{32, 64}, {32}, {64}};
    PointNet<float> network (config);
    network.initialize (6);
    network.setNumberOfThreads (2);
    LossOptions options;
    options.objective = Objective::UNSUP;
    options.comm_rows = 50;
    TrainingStep<float> step (network, options, 7);
    Adam<float> adam (network.getParameters ().size (), Adam<float>::Options ());
    const SyntheticFigure figure (FigureProportions (), 300, 8);
    std::vector<TrainingPair<float>> batch (2);
    for (int p = 0; p < 2; ++p) {
      batch[p].x = figure.computePoints (FigurePose::randomPose (10 + p));
      batch[p].y = figure.computePoints (FigurePose::randomPose (20 + p));
      for (int i = 0; i < 300; ++i)
        batch[p].map_xy.push_back (i);
    }
    LossValues values;
    for (int s = 0; s < 4; ++s)
      EXPECT_TRUE (step.step (batch, adam, values));
    std::vector<float> state = network.getParameters ();
    state.insert (state.end (), network.getBuffers ().begin (), network.getBuffers ().end ());
    return state;
  };
  const std::vector<float> first = train (), second = train ();
  ASSERT_EQ (first.size (), second.size ());
  EXPECT_EQ (std::memcmp (first.data (), second.data (), first.size () * sizeof (float)), 0);
}

namespace {

struct ShortTraining
{
  double initial_loss, final_loss;  //!< means of the first and the last 10 steps
  double learned, random;           //!< map errors between two unseen poses, as fractions of the height
};

// A few seconds of supervised training on synthetic figures in random poses.
ShortTraining
trainOnSyntheticFigures (MatchLoss match_loss)
{
  const int n = 400;
  const SyntheticFigure figure (FigureProportions (), n, 11);
  const float height = figure.getProportions ().getHeight ();
  InputNormalization normalization;
  normalization.target_rms = 0.5f;
  const auto cloud = [&] (std::uint64_t pose_seed) {
    Eigen::MatrixXf normalized;
    EXPECT_TRUE (normalization.apply (figure.computePoints (FigurePose::randomPose (pose_seed, 0.8f)), normalized));
    return normalized;
  };
  std::vector<int> identity (n);
  for (int i = 0; i < n; ++i)
    identity[i] = i;

  const PointNetConfig config{{64, 64, 128}, {128}, {128, 64}};
  PointNet<float> network (config);
  network.initialize (12);
  network.setNumberOfThreads (2);
  LossOptions options;
  options.objective = Objective::SUP;
  options.match_loss = match_loss;
  TrainingStep<float> step (network, options, 13);
  Adam<float>::Options adam_options;
  adam_options.learning_rate = 2e-3;
  Adam<float> adam (network.getParameters ().size (), adam_options);

  const int steps = 250, pairs = 4;
  std::vector<double> losses;
  for (int s = 0; s < steps; ++s) {
    std::vector<TrainingPair<float>> batch (pairs);
    for (int p = 0; p < pairs; ++p) {
      batch[p].x = cloud (1000 + 2 * (s * pairs + p));
      batch[p].y = cloud (1001 + 2 * (s * pairs + p));
      batch[p].map_xy = identity;
      batch[p].sym_x = batch[p].sym_y = figure.getSymmetry ();
    }
    LossValues values;
    EXPECT_TRUE (step.step (batch, adam, values));
    losses.push_back (values.total);
  }
  const auto mean = [&] (int first, int count) {
    double total = 0;
    for (int i = first; i < first + count; ++i)
      total += losses[i];
    return total / count;
  };

  const Eigen::MatrixXf test_x = cloud (7), test_y = cloud (8);
  Eigen::MatrixXf phi_x, phi_y;
  EXPECT_TRUE (network.embed (test_x, phi_x, 2));
  EXPECT_TRUE (network.embed (test_y, phi_y, 2));
  const Eigen::MatrixXf points_y = figure.computePoints (FigurePose::randomPose (8, 0.8f));
  const double learned = mapError (phi_x, phi_y, points_y, height);
  // A random map: each point matched to a uniformly drawn point.
  Random random (14);
  double random_error = 0;
  for (int i = 0; i < n; ++i)
    random_error += (points_y.row (int (random.uniformIndex (n))) - points_y.row (i)).norm ();
  random_error /= n * double (height);
  const ShortTraining result{mean (0, 10), mean (steps - 10, 10), learned, random_error};
  std::printf ("%s: loss %.2f -> %.2f; map error %.4f (random %.4f) of the height\n", matchLossName (match_loss),
               result.initial_loss, result.final_loss, learned, random_error);
  return result;
}

}  // namespace

TEST (TrainingStep, ShortTrainingOnSyntheticFiguresLearnsTheMap)
{
  // The loss falls at least 3-fold (measured: 31.1 -> 8.5) and the nearest-neighbour map is
  // at least 5 times more accurate than a random map (measured: 0.051 against 0.347).
  const ShortTraining r = trainOnSyntheticFigures (MatchLoss::POSITION);
  EXPECT_LT (r.final_loss, r.initial_loss / 3) << "initial " << r.initial_loss << ", final " << r.final_loss;
  EXPECT_LT (r.learned, r.random / 5) << "learned " << r.learned << ", random " << r.random;
  RecordProperty ("map_error_learned", std::to_string (r.learned));
  RecordProperty ("map_error_random", std::to_string (r.random));
}

TEST (TrainingStep, ShortTrainingWithTheLikelihoodLossLearnsTheMap)
{
  // Its loss has a floor far above zero (the embeddings are unit vectors, so at tau 0.3 no
  // row can put more than e^(2 / 0.3) times the weight of any other point on its true point):
  // it falls by at least a fifth (measured: 1873.6 -> 1352.1). The map is at least 5 times
  // more accurate than a random map (measured: 0.034, against 0.053 with L_NN).
  const ShortTraining r = trainOnSyntheticFigures (MatchLoss::LIKELIHOOD);
  EXPECT_LT (r.final_loss, 0.8 * r.initial_loss) << "initial " << r.initial_loss << ", final " << r.final_loss;
  EXPECT_LT (r.learned, r.random / 5) << "learned " << r.learned << ", random " << r.random;
}
