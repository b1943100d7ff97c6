#pragma once

#include <pcl/symmatch/embedding_model.h>
#include <pcl/symmatch/nn/adam.h>
#include <pcl/symmatch/training/augmentation.h>
#include <pcl/symmatch/training/training_shape.h>
#include <pcl/symmatch/training/training_step.h>

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief Training shapes whose embeddings make a model's reference (Trainer), and points of
 * each: a reference dense enough that a point of the right frame finds its part near.
 */
constexpr std::size_t reference_shapes = 8;
constexpr int reference_points = 512;

/** \brief Everything that decides a training run's result. The defaults are the paper's:
 * Adam at 1e-4, 8 pairs of 3000 points a step, tau 0.3, the objective's gamma.
 * \ingroup symmatch
 */
struct TrainerOptions
{
  LossOptions loss;
  int pairs = 8;
  int points = 3000;
  double learning_rate = 1e-4;
  /** \brief 0 keeps the learning rate constant (the paper's schedule). Otherwise the rate of
   * iteration t is learning_rate (1 + cos (pi t / cosine_iterations)) / 2, falling to 0 at
   * t = cosine_iterations and staying there: a short run then ends on small steps instead of
   * stopping wherever the constant rate's noise leaves it.
   */
  std::uint64_t cosine_iterations = 0;
  AugmentationOptions augmentation;
  std::uint64_t seed = 1;
  /** \brief Threads of the network (0: all cores). Part of the result: sums over threads
   * are added in another order with another count.
   */
  int threads = 0;

  /** \brief One line naming every option; a checkpoint stores it, and resuming under other
   * options is refused.
   */
  std::string
  describe () const;

  /** \brief False with a one-line reason for values no run can use. */
  bool
  check (std::string& error) const;
};

/** \brief A training run: the model, its optimiser and the random streams that draw the
 * batches, stepped one iteration at a time.
 *
 * Each step draws pairs (x, y), x != y, of one dataset (setShapes), builds them with
 * makeTrainingPair and takes one Adam step on the batch loss. serializeState captures
 * everything the next steps depend on, so a run restored from it continues exactly as the
 * uninterrupted run would have, bit for bit, with the same options and threads. The best
 * model by validation error (recordValidation) is kept alongside.
 * \ingroup symmatch
 */
class Trainer
{
public:
  Trainer (const TrainerOptions& options, const PointNetConfig& config, const InputNormalization& normalization);

  ~Trainer ();

  Trainer (const Trainer&) = delete;
  Trainer&
  operator= (const Trainer&) = delete;

  /** \brief The shapes pairs are drawn from: at least two of each dataset
   * (TrainingShape::dataset), with symmetry when the objective needs it (nn_nnsym, sup) or the
   * mirror augmentation takes it from the ground truth. They are oriented
   * (orientTrainingShapes), and with MirrorTruth::NEAREST their symmetric vertices are
   * replaced by voteMirrorSymmetry's, so that no symmetry ground truth is used. A pair's first
   * shape is drawn uniformly from all, its second from the other shapes of the first's dataset.
   */
  bool
  setShapes (std::vector<TrainingShape> shapes, std::string& error);

  /** \brief Data-parallel training over size processes, this one being rank: every process
   * draws the whole batch alike, trains on its share of the pairs, and reduce adds values
   * over the processes (TrainingStep::setDataParallel), so that all of them take the step one
   * process would take with the whole batch. Needs at least as many pairs as processes.
   */
  bool
  setDataParallel (int rank, int size, BatchReducer<float> reduce, std::string& error);

  /** \brief Starts the run from a trained model's weights (parameters and batch-norm running
   * statistics) instead of a random initialisation: fine-tuning. Refused after the first
   * iteration, and for a model of another architecture or input normalisation, but for one
   * that differs only in having no local support: this run's network grows it from that
   * model (PointNet::growFrom, the directions at a hundredth of their initial size).
   */
  bool
  setInitialModel (const EmbeddingModel& model, std::string& error);

  /** \brief One iteration; values gets the batch's losses. */
  bool
  step (LossValues& values, std::string& error);

  /** \brief Iterations taken so far. */
  std::uint64_t
  getIteration () const
  {
    return iteration_;
  }

  /** \brief The model as trained so far, its reference embeddings those of its network. */
  const EmbeddingModel&
  getModel () const
  {
    refreshReference ();
    return model_;
  }

  const TrainerOptions&
  getOptions () const
  {
    return options_;
  }

  /** \brief The learning rate of the next iteration (TrainerOptions::cosine_iterations). */
  double
  getLearningRate () const;

  /** \brief Flops of the matrix products of one step (TrainingStep::stepFlops), for rates. */
  double
  getStepFlops () const
  {
    return step_.stepFlops (std::size_t (options_.pairs), std::size_t (options_.points));
  }

  /** \brief TrainingStep::stepBytes of this process's share of the batch. */
  double
  getStepBytes () const
  {
    return step_.stepBytes (end_pair_ - first_pair_, std::size_t (options_.points));
  }

  /** \brief Records the validation error of the current model; keeps a copy of the model
   * when it is the lowest so far. Returns true when it is.
   */
  bool
  recordValidation (double error);

  /** \brief The lowest validation error recorded (infinity before any) and its iteration. */
  double
  getBestError () const
  {
    return best_error_;
  }
  std::uint64_t
  getBestIteration () const
  {
    return best_iteration_;
  }

  /** \brief The model of the lowest validation error, or the current one before any. */
  EmbeddingModel::Ptr
  getBestModel () const;

  /** \brief The run's state: options, iteration, model, optimiser moments, random streams
   * and the best model.
   */
  std::string
  serializeState () const;

  /** \brief Restores serializeState's bytes; refused (state unchanged) when they come from a
   * run with other options or another network, or are malformed.
   */
  bool
  deserializeState (const std::string& bytes, std::string& error);

private:
  bool
  needsSymmetry () const;

  /** \brief For a model that normalises into the principal frame, when the network has
   * changed since: its reference and turned reference embeddings (EmbeddingModel) from the
   * current network, of reference_points points (by a fixed draw, not the run's streams) of
   * each of up to reference_shapes training shapes spread over the list, each embedded as a
   * cloud of its own in every turn of its principal frame, the turn of its orientation
   * (orientedCandidate) the reference. Computed when the model is read rather than after
   * every step: 64 clouds of 512 points cost more than a step's forward pass.
   */
  void
  refreshReference () const;

  TrainerOptions options_;
  // The reference embeddings are a cache of the network's (refreshReference).
  mutable EmbeddingModel model_;
  mutable bool reference_current_ = false;
  TrainingStep<float> step_;
  Adam<float> adam_;
  std::unique_ptr<Random> random_;  // draws the pairs, their points and their augmentation
  std::vector<TrainingShape> shapes_;
  std::vector<std::vector<std::size_t>> dataset_members_;             // datasetMembers (shapes_)
  std::vector<std::pair<std::size_t, std::size_t>> member_position_;  // per shape: its dataset, its place there
  std::size_t first_pair_ = 0, end_pair_ = 0;                         // this process's share of the batch
  std::uint64_t iteration_ = 0;
  double best_error_ = std::numeric_limits<double>::infinity ();
  std::uint64_t best_iteration_ = 0;
  std::string best_model_;  // serialised
};

}  // namespace symmatch
}  // namespace pcl
