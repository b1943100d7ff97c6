#pragma once

#include "common/random.h"
#include "nn/impl/losses.hpp"
#include "nn/impl/point_net.hpp"
#include "nn/impl/soft_map.hpp"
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
int
TrainingStep<Scalar>::cloudsPerPair () const
{
  // Per pair the batch holds X, Y, or X, Xf, Y, Yf when a flipped copy is needed.
  return options_.objective == Objective::NN || options_.objective == Objective::SUP ? 2 : 4;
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
  if (global_pairs_ > 0 && first_pair_ + batch.size () > global_pairs_) {
    PCL_ERROR ("[pcl::symmatch::TrainingStep::checkBatch] pairs %zu to %zu are beyond the global batch of %zu\n",
               first_pair_, first_pair_ + batch.size () - 1, global_pairs_);
    return false;
  }
  if (!(options_.tau > 0) || !std::isfinite (options_.tau) || !std::isfinite (options_.gamma) || options_.gamma < 0 ||
      options_.flip_axis < 0 || options_.flip_axis > 2) {
    PCL_ERROR ("[pcl::symmatch::TrainingStep::checkBatch] tau must be positive, gamma non-negative and the flip axis "
               "0, 1 or 2\n");
    return false;
  }
  const bool needs_symmetry = options_.objective == Objective::SUP || options_.objective == Objective::NN_NNSYM;
  for (std::size_t p = 0; p < batch.size (); ++p) {
    const TrainingPair<Scalar>& pair = batch[p];
    if (pair.x.rows () == 0 || pair.y.rows () == 0 || pair.x.cols () != 3 || pair.y.cols () != 3)
      return fail ("clouds must be non-empty n x 3 matrices", p);
    if (!pair.x.allFinite () || !pair.y.allFinite ())
      return fail ("non-finite coordinates", p);
    if (!detail::indicesInRange (pair.map_xy, pair.x.rows (), pair.y.rows ()))
      return fail ("the ground-truth map needs one index of Y per point of X", p);
    if (needs_symmetry && (!detail::indicesInRange (pair.sym_x, pair.x.rows (), pair.x.rows ()) ||
                           !detail::indicesInRange (pair.sym_y, pair.y.rows (), pair.y.rows ())))
      return fail ("this objective needs a symmetry map (one index per point) for both clouds", p);
  }
  return true;
}

template <typename Scalar>
bool
TrainingStep<Scalar>::computeGradients (const std::vector<TrainingPair<Scalar>>& batch, LossValues& values)
{
  if (!checkBatch (batch))
    return false;
  using Matrix = MatrixT<Scalar>;
  using RowMatrix = RowMatrixT<Scalar>;
  const int per_pair = cloudsPerPair ();
  const bool flipped = per_pair == 4;
  const int axis = options_.flip_axis;
  const auto flip = [axis] (const Matrix& p) {
    Matrix f = p;
    f.col (axis) = -f.col (axis);
    return f;
  };

  std::vector<int> offsets{0};
  for (const auto& pair : batch)
    for (int c = 0; c < per_pair; ++c)
      offsets.push_back (offsets.back () + int (c < per_pair / 2 ? pair.x.rows () : pair.y.rows ()));
  Matrix& points = points_;
  points.resize (offsets.back (), 3);
  for (std::size_t p = 0; p < batch.size (); ++p) {
    const int* o = &offsets[p * per_pair];
    points.middleRows (o[0], batch[p].x.rows ()) = batch[p].x;
    points.middleRows (o[per_pair / 2], batch[p].y.rows ()) = batch[p].y;
    if (flipped) {
      points.middleRows (o[1], batch[p].x.rows ()) = flip (batch[p].x);
      points.middleRows (o[3], batch[p].y.rows ()) = flip (batch[p].y);
    }
  }
  network_.zeroGradients ();
  if (!network_.forward (points, offsets, tape_))
    return false;
  // One seed per pair of the global batch, drawn by every process alike, so that a pair's
  // sampled rows do not depend on how the batch is split over processes.
  const std::size_t global_pairs = global_pairs_ > 0 ? global_pairs_ : batch.size ();
  std::vector<std::uint64_t> seeds (global_pairs);
  for (std::uint64_t& seed : seeds)
    seed = random_->next ();

  const int threads = network_.getNumberOfThreads ();
  const Scalar tau = Scalar (options_.tau), gamma = Scalar (options_.gamma);
  const Scalar weight = Scalar (1) / Scalar (global_pairs);  // the batch loss is the mean over pairs
  const Matrix& embedding = tape_.embedding;
  Matrix& d_embedding = d_embedding_;
  d_embedding.setZero (embedding.rows (), embedding.cols ());
  values = LossValues ();
  RowMatrix &s_xy = s_xy_, &ds_xy = ds_xy_, &s_aux = s_aux_, &ds_aux = ds_aux_, &s_rows = s_rows_, &ds_rows = ds_rows_;
  for (std::size_t p = 0; p < batch.size (); ++p) {
    const TrainingPair<Scalar>& pair = batch[p];
    const int* o = &offsets[p * per_pair];
    std::vector<Matrix> phi (per_pair), d_phi (per_pair);
    for (int c = 0; c < per_pair; ++c) {
      phi[c] = embedding.middleRows (o[c], o[c + 1] - o[c]);
      d_phi[c] = Matrix::Zero (phi[c].rows (), phi[c].cols ());
    }
    Matrix& phi_x = phi[0];
    Matrix& phi_y = phi[per_pair / 2];
    Matrix& d_phi_x = d_phi[0];
    Matrix& d_phi_y = d_phi[per_pair / 2];

    softMap (phi_x, phi_y, tau, s_xy, threads);
    ds_xy.setZero (s_xy.rows (), s_xy.cols ());
    const Scalar nn = matchLoss (s_xy, pair.y, pair.map_xy, &ds_xy, weight);
    Scalar regularizer = 0;
    switch (options_.objective) {
    case Objective::NN:
      break;
    case Objective::SUP:
      regularizer = commSupLoss (s_xy, pair.sym_x, pair.sym_y, &ds_xy, weight * gamma, threads);
      break;
    case Objective::NN_NNSYM:
      // The self-map X -> Xf has ground truth i -> sym_x[i] (Xf keeps X's point order).
      for (int side = 0; side < 2; ++side) {
        const int c = 2 * side;
        const Matrix target = flip (side == 0 ? pair.x : pair.y);
        softMap (phi[c], phi[c + 1], tau, s_aux, threads);
        ds_aux.setZero (s_aux.rows (), s_aux.cols ());
        regularizer += Scalar (0.5) * matchLoss (s_aux, target, side == 0 ? pair.sym_x : pair.sym_y, &ds_aux,
                                                 Scalar (0.5) * weight * gamma);
        softMapBackward (phi[c], phi[c + 1], s_aux, tau, ds_aux, d_phi[c], d_phi[c + 1], threads);
      }
      break;
    case Objective::UNSUP: {
      const int n = int (phi_x.rows ());
      std::vector<int> rows;
      if (options_.comm_rows <= 0 || options_.comm_rows >= n) {
        rows.resize (n);
        for (int i = 0; i < n; ++i)
          rows[i] = i;
      }
      else
        rows = Random (seeds[first_pair_ + p]).sampleWithoutReplacement (n, options_.comm_rows);
      Matrix phi_xf_rows (rows.size (), phi_x.cols ());
      for (std::size_t k = 0; k < rows.size (); ++k)
        phi_xf_rows.row (k) = phi[1].row (rows[k]);
      softMap (phi_xf_rows, phi_x, tau, s_rows, threads);
      softMap (phi_y, phi[3], tau, s_aux, threads);
      ds_rows.setZero (s_rows.rows (), s_rows.cols ());
      ds_aux.setZero (s_aux.rows (), s_aux.cols ());
      CommUnsGrad<Scalar> grad{ds_rows, ds_xy, ds_aux};
      regularizer = commUnsLoss (s_rows, rows, s_xy, s_aux, &grad, weight * gamma, threads);
      Matrix d_phi_xf_rows = Matrix::Zero (phi_xf_rows.rows (), phi_xf_rows.cols ());
      softMapBackward (phi_xf_rows, phi_x, s_rows, tau, ds_rows, d_phi_xf_rows, d_phi_x, threads);
      for (std::size_t k = 0; k < rows.size (); ++k)
        d_phi[1].row (rows[k]) += d_phi_xf_rows.row (k);
      softMapBackward (phi_y, phi[3], s_aux, tau, ds_aux, d_phi_y, d_phi[3], threads);
      break;
    }
    }
    softMapBackward (phi_x, phi_y, s_xy, tau, ds_xy, d_phi_x, d_phi_y, threads);
    for (int c = 0; c < per_pair; ++c)
      d_embedding.middleRows (o[c], o[c + 1] - o[c]) = d_phi[c];
    values.nn += double (weight * nn);
    values.regularizer += double (weight * regularizer);
  }
  network_.backward (tape_, d_embedding);
  if (reduce_) {
    std::vector<Scalar>& gradients = network_.getGradients ();
    reduce_ (gradients.data (), gradients.size ());
    Scalar losses[2] = {Scalar (values.nn), Scalar (values.regularizer)};
    reduce_ (losses, 2);
    values.nn = double (losses[0]);
    values.regularizer = double (losses[1]);
  }
  values.total = values.nn + options_.gamma * values.regularizer;
  return true;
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
  const double maps = cloudsPerPair () == 4 ? 4.0 : 2.0;
  double rows = 0.0;
  if (options_.objective == Objective::UNSUP)
    rows = options_.comm_rows <= 0 ? nn : std::min (nn, double (options_.comm_rows));
  return double (sizeof (Scalar)) * (points * per_point + (maps + 2.0) * nn * nn + 2.0 * rows * nn);
}

}  // namespace symmatch
}  // namespace pcl
