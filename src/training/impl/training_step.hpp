#pragma once

#include "common/random.h"
#include "nn/impl/losses.hpp"
#include "nn/impl/point_net.hpp"
#include "nn/impl/soft_map.hpp"
#include <pcl/symmatch/nn/principal_frame.h>
#include <pcl/symmatch/training/training_step.h>

#include <pcl/console/print.h>

#include <algorithm>
#include <cmath>

namespace pcl {
namespace symmatch {

template <typename Scalar>
TrainingStep<Scalar>::TrainingStep (PointNet<Scalar>& network, const LossOptions& options, std::uint64_t seed)
: network_ (network), options_ (options), random_ (std::make_unique<Random> (seed))
{}

template <typename Scalar>
TrainingStep<Scalar>::~TrainingStep () = default;

template <typename Scalar>
bool
TrainingStep<Scalar>::flippedCopies () const
{
  return options_.objective == Objective::NN_NNSYM || options_.objective == Objective::UNSUP;
}

template <typename Scalar>
int
TrainingStep<Scalar>::cloudsPerPair () const
{
  // Per pair the batch holds X, Y, or X, Xf, Y, Yf when a flipped copy is needed, then the
  // turned X when there is a turn loss.
  return (flippedCopies () ? 4 : 2) + (options_.turn_weight > 0 ? 1 : 0);
}

template <typename Scalar>
bool
TrainingStep<Scalar>::checkBatch (const std::vector<TrainingPair<Scalar>>& batch) const
{
  const auto fail = [] (const char* what, std::size_t pair) {
    PCL_ERROR ("[pcl::symmatch::TrainingStep::checkBatch] pair %zu: %s\n", pair, what);
    return false;
  };
  if (batch.empty ()) {
    PCL_ERROR ("[pcl::symmatch::TrainingStep::checkBatch] the batch has no pair\n");
    return false;
  }
  // Every pair reads its seed from the global batch's list (computeGradients).
  const std::size_t global_pairs = global_pairs_ > 0 ? global_pairs_ : batch.size ();
  if (first_pair_ + batch.size () > global_pairs) {
    PCL_ERROR ("[pcl::symmatch::TrainingStep::checkBatch] pairs %zu to %zu are beyond the global batch of %zu\n",
               first_pair_, first_pair_ + batch.size () - 1, global_pairs);
    return false;
  }
  if (!(options_.tau > 0) || !std::isfinite (options_.tau) || !std::isfinite (options_.gamma) || options_.gamma < 0 ||
      options_.flip_axis < 0 || options_.flip_axis > 2 || !(options_.turn_weight >= 0) ||
      !std::isfinite (options_.turn_weight) || !(options_.turn_margin >= 0) || !std::isfinite (options_.turn_margin)) {
    PCL_ERROR ("[pcl::symmatch::TrainingStep::checkBatch] tau must be positive, gamma and the turn loss's weight and "
               "margin finite and non-negative, and the flip axis 0, 1 or 2\n");
    return false;
  }
  const bool needs_symmetry = options_.objective == Objective::SUP || options_.objective == Objective::NN_NNSYM;
  for (std::size_t p = 0; p < batch.size (); ++p) {
    const TrainingPair<Scalar>& pair = batch[p];
    if (pair.x.rows () == 0 || pair.y.rows () == 0 || pair.x.cols () != 3 || pair.y.cols () != 3)
      return fail ("clouds must be non-empty n x 3 matrices", p);
    if (!pair.x.allFinite () || !pair.y.allFinite ())
      return fail ("non-finite coordinates", p);
    // A partial X may have points without a partner (-1); Y is whole.
    if (!detail::indicesInRange (pair.map_xy, pair.x.rows (), pair.y.rows (), true))
      return fail ("the ground-truth map needs one index of Y (or -1) per point of X", p);
    if (needs_symmetry && (!detail::indicesInRange (pair.sym_x, pair.x.rows (), pair.x.rows (), true) ||
                           !detail::indicesInRange (pair.sym_y, pair.y.rows (), pair.y.rows ())))
      return fail ("this objective needs a symmetry map (one index per point) for both clouds", p);
  }
  return true;
}

template <typename Scalar>
MatrixT<Scalar>
TrainingStep<Scalar>::flip (const MatrixT<Scalar>& points) const
{
  MatrixT<Scalar> f = points;
  f.col (options_.flip_axis) = -f.col (options_.flip_axis);
  return f;
}

template <typename Scalar>
MatrixT<Scalar>
TrainingStep<Scalar>::turn (const MatrixT<Scalar>& points, std::uint64_t seed) const
{
  // The turns are a group whose first element is the identity, so that a cloud in its
  // training frame, turned by one of the others, is the cloud in another of its candidates.
  const Eigen::Matrix3d& turn = principalFrameTurns ()[1 + std::size_t (seed % 7)];
  return points * turn.transpose ().cast<Scalar> ();
}

template <typename Scalar>
bool
TrainingStep<Scalar>::forwardBatch (const std::vector<TrainingPair<Scalar>>& batch,
                                    const std::vector<std::uint64_t>& seeds, std::vector<int>& offsets)
{
  std::vector<MatrixT<Scalar>> clouds;
  for (std::size_t p = 0; p < batch.size (); ++p) {
    clouds.push_back (batch[p].x);
    if (flippedCopies ())
      clouds.push_back (flip (batch[p].x));
    clouds.push_back (batch[p].y);
    if (flippedCopies ())
      clouds.push_back (flip (batch[p].y));
    if (options_.turn_weight > 0)
      clouds.push_back (turn (batch[p].x, seeds[first_pair_ + p]));
  }
  offsets.assign (1, 0);
  for (const MatrixT<Scalar>& cloud : clouds)
    offsets.push_back (offsets.back () + int (cloud.rows ()));
  points_.resize (offsets.back (), 3);
  for (std::size_t c = 0; c < clouds.size (); ++c)
    points_.middleRows (offsets[c], clouds[c].rows ()) = clouds[c];
  network_.zeroGradients ();
  return network_.forward (points_, offsets, tape_);
}

template <typename Scalar>
std::vector<typename TrainingStep<Scalar>::CloudEmbedding*>
TrainingStep<Scalar>::batchOrder (PairEmbeddings& phi) const
{
  std::vector<CloudEmbedding*> order = {&phi.x, &phi.y};
  if (flippedCopies ())
    order = {&phi.x, &phi.x_flipped, &phi.y, &phi.y_flipped};
  if (options_.turn_weight > 0)
    order.push_back (&phi.x_turned);
  return order;
}

template <typename Scalar>
void
TrainingStep<Scalar>::getPairEmbeddings (const int* offsets, PairEmbeddings& phi)
{
  const std::vector<CloudEmbedding*> clouds = batchOrder (phi);
  for (std::size_t c = 0; c < clouds.size (); ++c) {
    clouds[c]->phi = tape_.embedding.middleRows (offsets[c], offsets[c + 1] - offsets[c]);
    clouds[c]->d_phi = MatrixT<Scalar>::Zero (clouds[c]->phi.rows (), clouds[c]->phi.cols ());
  }
}

template <typename Scalar>
void
TrainingStep<Scalar>::setPairGradients (const int* offsets, PairEmbeddings& phi)
{
  const std::vector<CloudEmbedding*> clouds = batchOrder (phi);
  for (std::size_t c = 0; c < clouds.size (); ++c)
    d_embedding_.middleRows (offsets[c], offsets[c + 1] - offsets[c]) = clouds[c]->d_phi;
}

template <typename Scalar>
bool
TrainingStep<Scalar>::computeGradients (const std::vector<TrainingPair<Scalar>>& batch, LossValues& values)
{
  if (!checkBatch (batch))
    return false;
  // One seed per pair of the global batch, drawn by every process alike, so that a pair's
  // sampled rows and turn do not depend on how the batch is split over processes.
  const std::size_t global_pairs = global_pairs_ > 0 ? global_pairs_ : batch.size ();
  std::vector<std::uint64_t> seeds (global_pairs);
  for (std::uint64_t& seed : seeds)
    seed = random_->next ();
  std::vector<int> offsets;
  if (!forwardBatch (batch, seeds, offsets))
    return false;

  const Scalar weight = Scalar (1) / Scalar (global_pairs);  // the batch loss is the mean over pairs
  d_embedding_.setZero (tape_.embedding.rows (), tape_.embedding.cols ());
  values = LossValues ();
  PairEmbeddings phi;
  for (std::size_t p = 0; p < batch.size (); ++p) {
    const int* o = &offsets[p * cloudsPerPair ()];
    getPairEmbeddings (o, phi);
    const PairLoss loss = pairLoss (batch[p], phi, weight, seeds[first_pair_ + p]);
    setPairGradients (o, phi);
    values.nn += double (weight * loss.nn);
    values.regularizer += double (weight * loss.regularizer);
    values.turn += double (weight * loss.turn);
  }
  network_.backward (tape_, d_embedding_);
  if (reduce_) {
    std::vector<Scalar>& gradients = network_.getGradients ();
    reduce_ (gradients.data (), gradients.size ());
    Scalar losses[3] = {Scalar (values.nn), Scalar (values.regularizer), Scalar (values.turn)};
    reduce_ (losses, 3);
    values.nn = double (losses[0]);
    values.regularizer = double (losses[1]);
    values.turn = double (losses[2]);
  }
  values.total = values.nn + options_.gamma * values.regularizer + options_.turn_weight * values.turn;
  return true;
}

template <typename Scalar>
typename TrainingStep<Scalar>::PairLoss
TrainingStep<Scalar>::pairLoss (const TrainingPair<Scalar>& pair, PairEmbeddings& phi, Scalar weight,
                                std::uint64_t seed)
{
  PairLoss loss{Scalar (0), Scalar (0), Scalar (0)};
  switch (options_.objective) {
  case Objective::NN:
    loss = nnObjective (pair, phi, weight);
    break;
  case Objective::NN_NNSYM:
    loss = nnNnsymObjective (pair, phi, weight);
    break;
  case Objective::SUP:
    loss = supObjective (pair, phi, weight);
    break;
  case Objective::UNSUP:
    loss = unsupObjective (pair, phi, weight, seed);
    break;
  }
  if (options_.turn_weight > 0)
    loss.turn = turnLoss (phi.x.phi, phi.x_turned.phi, phi.y.phi, Scalar (options_.turn_margin), &phi.x.d_phi,
                          &phi.x_turned.d_phi, &phi.y.d_phi, weight * Scalar (options_.turn_weight));
  return loss;
}

template <typename Scalar>
typename TrainingStep<Scalar>::PairLoss
TrainingStep<Scalar>::nnObjective (const TrainingPair<Scalar>& pair, PairEmbeddings& phi, Scalar weight)
{
  const Scalar nn = pairMatchLoss (pair, phi, weight);
  pairMatchBackward (phi);
  return {nn, Scalar (0), Scalar (0)};
}

template <typename Scalar>
typename TrainingStep<Scalar>::PairLoss
TrainingStep<Scalar>::nnNnsymObjective (const TrainingPair<Scalar>& pair, PairEmbeddings& phi, Scalar weight)
{
  const Scalar nn = pairMatchLoss (pair, phi, weight);
  // The regularizer is (L_NN(X -> Xf) + L_NN(Y -> Yf)) / 2.
  const Scalar half_weight = Scalar (0.5) * weight * Scalar (options_.gamma);
  Scalar regularizer = 0;
  regularizer += Scalar (0.5) * flipMatchLoss (pair.x, pair.sym_x, phi.x, phi.x_flipped, half_weight);
  regularizer += Scalar (0.5) * flipMatchLoss (pair.y, pair.sym_y, phi.y, phi.y_flipped, half_weight);
  pairMatchBackward (phi);
  return {nn, regularizer, Scalar (0)};
}

template <typename Scalar>
typename TrainingStep<Scalar>::PairLoss
TrainingStep<Scalar>::supObjective (const TrainingPair<Scalar>& pair, PairEmbeddings& phi, Scalar weight)
{
  const Scalar nn = pairMatchLoss (pair, phi, weight);
  const Scalar comm = commSupLoss (s_xy_, pair.sym_x, pair.sym_y, &ds_xy_, weight * Scalar (options_.gamma),
                                   network_.getNumberOfThreads ());
  pairMatchBackward (phi);
  return {nn, comm, Scalar (0)};
}

template <typename Scalar>
typename TrainingStep<Scalar>::PairLoss
TrainingStep<Scalar>::unsupObjective (const TrainingPair<Scalar>& pair, PairEmbeddings& phi, Scalar weight,
                                      std::uint64_t seed)
{
  using Matrix = MatrixT<Scalar>;
  const int threads = network_.getNumberOfThreads ();
  const Scalar tau = Scalar (options_.tau);
  const Scalar nn = pairMatchLoss (pair, phi, weight);
  // A = S_XfX S_XY - S_XY S_YYf on the sampled rows R of X: S_XfX holds the rows R of Xf.
  const std::vector<int> rows = commRows (int (phi.x.phi.rows ()), seed);
  Matrix phi_xf_rows (rows.size (), phi.x.phi.cols ());
  for (std::size_t k = 0; k < rows.size (); ++k)
    phi_xf_rows.row (k) = phi.x_flipped.phi.row (rows[k]);
  softMap (phi_xf_rows, phi.x.phi, tau, s_rows_, threads);
  softMap (phi.y.phi, phi.y_flipped.phi, tau, s_aux_, threads);
  ds_rows_.setZero (s_rows_.rows (), s_rows_.cols ());
  ds_aux_.setZero (s_aux_.rows (), s_aux_.cols ());
  CommUnsGrad<Scalar> grad{ds_rows_, ds_xy_, ds_aux_};
  const Scalar comm = commUnsLoss (s_rows_, rows, s_xy_, s_aux_, &grad, weight * Scalar (options_.gamma), threads);
  Matrix d_phi_xf_rows = Matrix::Zero (phi_xf_rows.rows (), phi_xf_rows.cols ());
  softMapBackward (phi_xf_rows, phi.x.phi, s_rows_, tau, ds_rows_, d_phi_xf_rows, phi.x.d_phi, threads);
  for (std::size_t k = 0; k < rows.size (); ++k)
    phi.x_flipped.d_phi.row (rows[k]) += d_phi_xf_rows.row (k);
  softMapBackward (phi.y.phi, phi.y_flipped.phi, s_aux_, tau, ds_aux_, phi.y.d_phi, phi.y_flipped.d_phi, threads);
  pairMatchBackward (phi);
  return {nn, comm, Scalar (0)};
}

template <typename Scalar>
Scalar
TrainingStep<Scalar>::pairMatchLoss (const TrainingPair<Scalar>& pair, const PairEmbeddings& phi, Scalar weight)
{
  softMap (phi.x.phi, phi.y.phi, Scalar (options_.tau), s_xy_, network_.getNumberOfThreads ());
  ds_xy_.setZero (s_xy_.rows (), s_xy_.cols ());
  return matchLoss (s_xy_, pair.y, pair.map_xy, &ds_xy_, weight);
}

template <typename Scalar>
void
TrainingStep<Scalar>::pairMatchBackward (PairEmbeddings& phi)
{
  softMapBackward (phi.x.phi, phi.y.phi, s_xy_, Scalar (options_.tau), ds_xy_, phi.x.d_phi, phi.y.d_phi,
                   network_.getNumberOfThreads ());
}

template <typename Scalar>
Scalar
TrainingStep<Scalar>::flipMatchLoss (const MatrixT<Scalar>& points, const std::vector<int>& sym, CloudEmbedding& cloud,
                                     CloudEmbedding& flipped, Scalar weight)
{
  const int threads = network_.getNumberOfThreads ();
  const Scalar tau = Scalar (options_.tau);
  softMap (cloud.phi, flipped.phi, tau, s_aux_, threads);
  ds_aux_.setZero (s_aux_.rows (), s_aux_.cols ());
  const Scalar loss = matchLoss (s_aux_, flip (points), sym, &ds_aux_, weight);
  softMapBackward (cloud.phi, flipped.phi, s_aux_, tau, ds_aux_, cloud.d_phi, flipped.d_phi, threads);
  return loss;
}

template <typename Scalar>
std::vector<int>
TrainingStep<Scalar>::commRows (int n, std::uint64_t seed) const
{
  if (options_.comm_rows > 0 && options_.comm_rows < n)
    return Random (seed).sampleWithoutReplacement (n, options_.comm_rows);
  std::vector<int> rows (n);
  for (int i = 0; i < n; ++i)
    rows[i] = i;
  return rows;
}

template <typename Scalar>
bool
TrainingStep<Scalar>::step (const std::vector<TrainingPair<Scalar>>& batch, Adam<Scalar>& optimizer, LossValues& values)
{
  if (!computeGradients (batch, values))
    return false;
  optimizer.step (network_.getParameters (), network_.getGradients ());
  return true;
}

template <typename Scalar>
Scalar
TrainingStep<Scalar>::matchLoss (const RowMatrixT<Scalar>& s, const MatrixT<Scalar>& points,
                                 const std::vector<int>& map, RowMatrixT<Scalar>* ds, Scalar weight) const
{
  return options_.match_loss == MatchLoss::LIKELIHOOD ? likelihoodLoss (s, map, ds, weight)
                                                      : nnLoss (s, points, map, ds, weight);
}

template <typename Scalar>
double
TrainingStep<Scalar>::stepFlops (std::size_t n_pairs, std::size_t n) const
{
  const std::size_t clouds = n_pairs * cloudsPerPair ();
  const double nn = double (n), k = double (network_.getConfig ().embedding_size);
  double flops = network_.forwardFlops (clouds * n, clouds) + network_.backwardFlops (clouds * n, clouds);
  // A soft map costs one n x n x k product forward and two backward; L_NN two n x n x 3,
  // the likelihood loss nothing of that order.
  const double soft_map = 6 * nn * nn * k, nn_loss = options_.match_loss == MatchLoss::POSITION ? 12 * nn * nn : 0.0;
  double per_pair = soft_map + nn_loss;
  if (options_.objective == Objective::NN_NNSYM)
    per_pair += 2 * (soft_map + nn_loss);
  if (options_.objective == Objective::UNSUP) {
    const double r = options_.comm_rows <= 0 || std::size_t (options_.comm_rows) >= n ? nn : options_.comm_rows;
    per_pair += 6 * r * nn * k + soft_map + 12 * r * nn * nn;
  }
  if (options_.turn_weight > 0)  // the nearest rows of X and of the turned X in Y
    per_pair += 4 * nn * nn * k;
  return flops + double (n_pairs) * per_pair;
}

template <typename Scalar>
double
TrainingStep<Scalar>::stepBytes (std::size_t n_pairs, std::size_t n) const
{
  const PointNetConfig& config = network_.getConfig ();
  // Per point of the batch: its coordinates, the raw and normalised embedding and its
  // gradient, and each per-point layer's normalised values and activations.
  double per_point = 3.0 + 3.0 * double (config.embedding_size);
  for (const std::vector<int>* widths : {&config.point_widths, &config.head_widths})
    for (int width : *widths)
      per_point += 2.0 * double (width);
  const double points = double (n_pairs) * double (cloudsPerPair ()) * double (n), nn = double (n);
  // A pair's soft maps and their gradients (X -> Y; and X -> Xf or Y -> Yf with flipped
  // copies), the rows of the unsupervised estimator, and two n x n temporaries of the losses.
  const double maps = flippedCopies () ? 4.0 : 2.0;
  double rows = 0.0;
  if (options_.objective == Objective::UNSUP)
    rows = options_.comm_rows <= 0 ? nn : std::min (nn, double (options_.comm_rows));
  return double (sizeof (Scalar)) * (points * per_point + (maps + 2.0) * nn * nn + 2.0 * rows * nn);
}

}  // namespace symmatch
}  // namespace pcl
