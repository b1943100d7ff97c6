#pragma once

#include <pcl/symmatch/nn/adam.h>
#include <pcl/symmatch/nn/point_net.h>

#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

class Random;  // the library's seeded generator (internal)

/** \brief What a training step minimises (method.md, "Losses").
 * \ingroup symmatch
 */
enum class Objective
{
  NN,        //!< L_NN
  NN_NNSYM,  //!< L_NN + gamma (L_NN(X -> Xf, T_sym_X) + L_NN(Y -> Yf, T_sym_Y)) / 2
  SUP,       //!< L_NN + gamma L_comm_sup
  UNSUP      //!< L_NN + gamma L_comm_uns
};

/** \brief "nn", "nn_nnsym", "sup", "unsup"; false for another name. */
bool
parseObjective (const std::string& name, Objective& objective);
const char*
objectiveName (Objective objective);

/** \brief How a soft map is held to its ground-truth map: wherever the objective has an L_NN
 * term (the pairwise map, and the self-maps of NN_NNSYM), that term is one of these.
 * \ingroup symmatch
 */
enum class MatchLoss
{
  POSITION,   //!< L_NN, the paper's: |S P_Y - T P_Y|^2, the row's mean position against the true one
  LIKELIHOOD  //!< -sum_i log S[i, T(i)], the row's weight on the true point (likelihoodLoss)
};

/** \brief "position", "likelihood"; false for another name. */
bool
parseMatchLoss (const std::string& name, MatchLoss& loss);
const char*
matchLossName (MatchLoss loss);

/** \brief The paper's gamma: 1 for sup (and for the NN_sym ablation), 0.2 for unsup, 0 for nn. */
double
defaultGamma (Objective objective);

/** \brief One training pair: coordinates as the network sees them (already normalised) and
 * the ground truth. sym_x / sym_y are needed by SUP and NN_NNSYM only.
 * \ingroup symmatch
 */
template <typename Scalar>
struct TrainingPair
{
  MatrixT<Scalar> x, y;           //!< n_X x 3, n_Y x 3
  std::vector<int> map_xy;        //!< for each point of X, its corresponding point of Y (-1: none)
  std::vector<int> sym_x, sym_y;  //!< for each point, its symmetric point in the same cloud (-1 in X: none)
};

/** \brief The objective of a step, its match loss and their constants (method.md, "Losses").
 * \ingroup symmatch
 */
struct LossOptions
{
  Objective objective = Objective::SUP;
  MatchLoss match_loss = MatchLoss::POSITION;
  double gamma = 1.0;
  double tau = 0.3;
  /** \brief Rows of A sampled by the unsupervised commutativity estimator; a value <= 0 or at
   * least the cloud size gives the exact loss.
   */
  int comm_rows = 256;
  /** \brief The axis the flipped clouds Xf, Yf are reflected along (0 = x). */
  int flip_axis = 0;
  /** \brief Weight of the turn loss (turnLoss), 0 for none. With it, every pair's X is also
   * seen in one of the 7 other turns of principalFrameTurns (drawn by the pair's seed), which
   * must score turn_margin worse against Y than X does: it teaches the frame choice of
   * principal-frame models (doc/training.md, "Frames").
   */
  double turn_weight = 0.0;
  double turn_margin = 0.2;
};

/** \brief Batch means of the loss and of its terms (the turn loss's unweighted, as the regularizer's).
 * \ingroup symmatch
 */
struct LossValues
{
  double total = 0, nn = 0, regularizer = 0, turn = 0;
};

/** \brief Forward, losses and backward of one batch of pairs through one network (Siamese:
 * every cloud of the batch, flipped ones included, goes through a single forward call, so
 * batch-norm statistics are over the whole batch). The batch loss is the mean over pairs.
 * \ingroup symmatch
 */
template <typename Scalar>
class TrainingStep
{
public:
  TrainingStep (PointNet<Scalar>& network, const LossOptions& options, std::uint64_t seed = 0);
  ~TrainingStep ();

  /** \brief Zeroes and fills network.getGradients() with the gradient of the batch loss.
   * Returns false (PCL_ERROR) on a malformed batch (empty, non-finite, mismatched sizes,
   * missing symmetry maps).
   */
  bool
  computeGradients (const std::vector<TrainingPair<Scalar>>& batch, LossValues& values);

  /** \brief computeGradients, then one optimiser update. */
  bool
  step (const std::vector<TrainingPair<Scalar>>& batch, Adam<Scalar>& optimizer, LossValues& values);

  /** \brief Floating-point operations of the matrix products of one step on n_pairs pairs of
   * n points each (network forward and backward, soft maps and losses).
   */
  double
  stepFlops (std::size_t n_pairs, std::size_t n) const;

  /** \brief An estimate of the memory a step on n_pairs pairs of n points each holds at its
   * peak, in bytes: the network's tape over all the batch's clouds, and one pair's soft maps
   * (n x n each, with their gradients and the temporaries of the losses). Known before
   * anything is allocated, so a run that would not fit can be refused; doc/training.md
   * compares it with measured peaks.
   */
  double
  stepBytes (std::size_t n_pairs, std::size_t n) const;

  const LossOptions&
  getOptions () const
  {
    return options_;
  }

  /** \brief Data-parallel training: the batches given to this process are pairs
   * [first_pair, first_pair + size) of global batches of global_pairs pairs, and reduce adds
   * values over all processes. The loss is then the mean over the global batch, the
   * network's batch norm uses the whole batch's statistics (PointNet::setBatchReducer, set
   * here too) and the gradients are summed over the processes, so that every process takes
   * the step one process with the whole batch would take.
   */
  void
  setDataParallel (std::size_t first_pair, std::size_t global_pairs, BatchReducer<Scalar> reduce)
  {
    first_pair_ = first_pair;
    global_pairs_ = global_pairs;
    reduce_ = reduce;
    network_.setBatchReducer (std::move (reduce));
  }
  Random&
  getRandom ()
  {
    return *random_;
  }
  const Random&
  getRandom () const
  {
    return *random_;
  }

private:
  /** \brief The embedding of one cloud of the batch and the gradient of the loss with respect to it. */
  struct CloudEmbedding
  {
    MatrixT<Scalar> phi, d_phi;
  };
  /** \brief The embeddings of one pair's clouds; the flipped copies Xf, Yf stay empty when the
   * objective has none, the turned X when there is no turn loss.
   */
  struct PairEmbeddings
  {
    CloudEmbedding x, x_flipped, y, y_flipped, x_turned;
  };
  /** \brief One pair's loss terms, unweighted: L_NN of X -> Y, the objective's regularizer and the turn loss. */
  struct PairLoss
  {
    Scalar nn, regularizer, turn;
  };

  bool
  checkBatch (const std::vector<TrainingPair<Scalar>>& batch) const;
  int
  cloudsPerPair () const;
  /** \brief Whether the objective needs the flipped copies Xf, Yf. */
  bool
  flippedCopies () const;
  /** \brief The points reflected along the options' flip axis. */
  MatrixT<Scalar>
  flip (const MatrixT<Scalar>& points) const;
  /** \brief The pair's X in the other turn of principalFrameTurns its seed draws. */
  MatrixT<Scalar>
  turn (const MatrixT<Scalar>& points, std::uint64_t seed) const;
  /** \brief Zeroes the gradients and runs the network over all the batch's clouds; offsets
   * receives where each cloud starts in the batch (and, last, its size). seeds are the
   * global batch's pair seeds.
   */
  bool
  forwardBatch (const std::vector<TrainingPair<Scalar>>& batch, const std::vector<std::uint64_t>& seeds,
                std::vector<int>& offsets);
  /** \brief The pair's clouds in the batch's order: X, Y, or X, Xf, Y, Yf with flipped copies,
   * then the turned X with a turn loss.
   */
  std::vector<CloudEmbedding*>
  batchOrder (PairEmbeddings& phi) const;
  /** \brief Copies out the embeddings of the pair whose clouds start at offsets[0], with zero gradients. */
  void
  getPairEmbeddings (const int* offsets, PairEmbeddings& phi);
  /** \brief Writes the pair's embedding gradients into the batch's. */
  void
  setPairGradients (const int* offsets, PairEmbeddings& phi);

  /** \brief The pair's objective's loss; adds its gradients to phi's. seed draws the rows of
   * the unsupervised estimator.
   */
  PairLoss
  pairLoss (const TrainingPair<Scalar>& pair, PairEmbeddings& phi, Scalar weight, std::uint64_t seed);
  /** \brief One per Objective: the pair's loss terms, their gradients added to phi's. */
  PairLoss
  nnObjective (const TrainingPair<Scalar>& pair, PairEmbeddings& phi, Scalar weight);
  PairLoss
  nnNnsymObjective (const TrainingPair<Scalar>& pair, PairEmbeddings& phi, Scalar weight);
  PairLoss
  supObjective (const TrainingPair<Scalar>& pair, PairEmbeddings& phi, Scalar weight);
  PairLoss
  unsupObjective (const TrainingPair<Scalar>& pair, PairEmbeddings& phi, Scalar weight, std::uint64_t seed);

  /** \brief The soft map X -> Y (s_xy_) and its match loss, whose gradient it puts in ds_xy_;
   * the objective may add its regularizer's before pairMatchBackward.
   */
  Scalar
  pairMatchLoss (const TrainingPair<Scalar>& pair, const PairEmbeddings& phi, Scalar weight);
  /** \brief Backward of the soft map X -> Y from ds_xy_ into the gradients of X and Y. */
  void
  pairMatchBackward (PairEmbeddings& phi);
  /** \brief The match loss of the self-map of a cloud onto its flipped copy, whose ground truth
   * is i -> sym[i] (the copy keeps the cloud's point order); adds its gradients to both.
   */
  Scalar
  flipMatchLoss (const MatrixT<Scalar>& points, const std::vector<int>& sym, CloudEmbedding& cloud,
                 CloudEmbedding& flipped, Scalar weight);
  /** \brief The rows of X the unsupervised estimator uses for a cloud of n points: all of them,
   * or options_.comm_rows drawn from seed.
   */
  std::vector<int>
  commRows (int n, std::uint64_t seed) const;
  /** \brief The options' match loss of soft map s against map (into points when it is L_NN). */
  Scalar
  matchLoss (const RowMatrixT<Scalar>& s, const MatrixT<Scalar>& points, const std::vector<int>& map,
             RowMatrixT<Scalar>* ds, Scalar weight) const;

  PointNet<Scalar>& network_;
  LossOptions options_;
  std::unique_ptr<Random> random_;
  std::size_t first_pair_ = 0, global_pairs_ = 0;  // 0: the batch is the whole batch
  BatchReducer<Scalar> reduce_;
  // Kept from step to step: the n x n maps are too large for the allocator to recycle, and
  // fresh pages cost more than the arithmetic on them.
  typename PointNet<Scalar>::Tape tape_;
  MatrixT<Scalar> points_, d_embedding_;
  RowMatrixT<Scalar> s_xy_, ds_xy_, s_aux_, ds_aux_, s_rows_, ds_rows_;
};

}  // namespace symmatch
}  // namespace pcl
