#pragma once

#include <pcl/symmatch/nn/layers.h>

#include <pcl/memory.h>

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief Architecture of the embedding PointNet; stored with every model.
 *
 * Per-point MLP (3 -> point_widths), max-pool over the points of each cloud, global MLP
 * (-> global_widths), the global vector concatenated to every point's last per-point
 * feature, per-point head (-> head_widths), a last linear layer to embedding_size and
 * per-point L2 normalisation. Every hidden layer is linear + batch norm + ReLU. With a
 * local radius, the first layer adds to each point's linear term the local support of its
 * neighbourhood within that radius (localSupport), in its own directions.
 * \ingroup symmatch
 */
struct PointNetConfig
{
  std::vector<int> point_widths{64, 64, 64, 128, 1024};
  std::vector<int> global_widths{256, 256};
  std::vector<int> head_widths{512, 256, 256};
  int embedding_size = 20;
  /** \brief Radius of the first layer's local support in the network's coordinates (those
   * of the input normalisation); 0: no local support.
   */
  float local_radius = 0.0f;

  /** \brief True when every width is in [1, 65536], neither the per-point MLP nor the head
   * is empty (the global MLP may be) and the local radius is finite and in [0, 1e6]; else
   * fills reason with a one-line explanation.
   */
  bool
  isValid (std::string& reason) const;

  /** \brief Where a layer is in the network. */
  enum class Stage
  {
    POINT,   //!< the per-point MLP
    GLOBAL,  //!< the global MLP, after the max-pool
    HEAD,    //!< the per-point head
    OUTPUT,  //!< the last linear layer, without batch norm
    LOCAL    //!< the first layer's local support directions: a weight without bias
  };

  /** \brief Calls visit (stage, in, out) for every layer in the order of the parameter
   * layout, with its input and output widths: the one walk of the architecture, for the
   * network's slots and for the counts a model file must hold. The local support comes
   * last, so that a network without it has the same layout as the first part of one with it.
   */
  template <typename Visit>
  void
  forEachLayer (Visit&& visit) const
  {
    std::uint64_t in = 3;
    for (int width : point_widths) {
      visit (Stage::POINT, in, std::uint64_t (width));
      in = std::uint64_t (width);
    }
    const std::uint64_t local_width = in;
    for (int width : global_widths) {
      visit (Stage::GLOBAL, in, std::uint64_t (width));
      in = std::uint64_t (width);
    }
    in += local_width;  // the head sees [per-point feature | global feature]
    for (int width : head_widths) {
      visit (Stage::HEAD, in, std::uint64_t (width));
      in = std::uint64_t (width);
    }
    visit (Stage::OUTPUT, in, std::uint64_t (embedding_size));
    if (local_radius > 0.0f)
      visit (Stage::LOCAL, 3, std::uint64_t (point_widths.front ()));
  }

  bool
  operator== (const PointNetConfig& other) const;
  bool
  operator!= (const PointNetConfig& other) const
  {
    return !(*this == other);
  }
};

/** \brief The embedding network: one implementation for inference and training.
 *
 * Activations are points x channels matrices; a batch of clouds is the row-wise stack of
 * its clouds, delimited by offsets (B + 1 entries, offsets[0] = 0, offsets[B] = rows).
 * Parameters and their gradients are flat vectors (for the optimiser and the model
 * file); the layout is fixed by the config: for every layer in order (per-point, global,
 * head, output) the weight (out x in, row-major), the bias, and for hidden layers the
 * batch-norm scale and shift. Batch-norm running means and variances live in a separate
 * buffer vector, two per hidden layer.
 * \ingroup symmatch
 */
template <typename Scalar>
class PointNet
{
public:
  using Ptr = shared_ptr<PointNet<Scalar>>;
  using ConstPtr = shared_ptr<const PointNet<Scalar>>;
  using Matrix = MatrixT<Scalar>;

  /** \brief Everything a training forward pass keeps for the backward pass. */
  struct Tape
  {
    std::vector<int> offsets;
    Matrix points;
    Eigen::MatrixXi local_argmax;  // points x first width: the neighbour that won each local support
    std::vector<BatchNormCache<Scalar>> point_layers, global_layers, head_layers;
    Eigen::MatrixXi argmax;  // clouds x last point width: the point that won the max-pool
    Matrix pooled;           // clouds x last point width
    Matrix raw;              // points x embedding_size, before L2 normalisation
    Matrix embedding;        // points x embedding_size
  };

  /** \brief A network of config's architecture (the default one, with PCL_ERROR, when config
   * is invalid), initialised with seed 0.
   */
  explicit PointNet (const PointNetConfig& config = PointNetConfig ());

  /** \brief A network of config's architecture with these parameters and buffers, in the
   * layout getParameters () and getBuffers () describe, as a model file holds them: nothing
   * is drawn or copied. When config is invalid or a count does not match it, PCL_ERROR and
   * the network of the first constructor.
   */
  PointNet (const PointNetConfig& config, std::vector<Scalar> parameters, std::vector<Scalar> buffers);

  const PointNetConfig&
  getConfig () const
  {
    return config_;
  }

  /** \brief PyTorch's default initialisation: weights and biases U(-1/sqrt(fan_in),
   * 1/sqrt(fan_in)), batch-norm scale 1, shift 0, running mean 0 and variance 1; the local
   * support directions as the first layer's weights.
   */
  void
  initialize (std::uint64_t seed);

  /** \brief Takes the parameters and buffers of a network that differs from this one only in
   * having no local support (its layout is the first part of this one's), and scales this
   * network's local support directions by local_scale: a small scale starts from the
   * other network's function with directions that can still learn (at 0 every support is 0
   * and its gradient too). False when the other network is not of that kind.
   */
  bool
  growFrom (const PointNet<Scalar>& other, Scalar local_scale);

  std::vector<Scalar>&
  getParameters ()
  {
    return parameters_;
  }
  const std::vector<Scalar>&
  getParameters () const
  {
    return parameters_;
  }
  /** \brief The parameters' gradients, as many as the parameters once zeroGradients or
   * backward has run; empty before (a network that only infers keeps none).
   */
  std::vector<Scalar>&
  getGradients ()
  {
    return gradients_;
  }
  const std::vector<Scalar>&
  getGradients () const
  {
    return gradients_;
  }
  std::vector<Scalar>&
  getBuffers ()
  {
    return buffers_;
  }
  const std::vector<Scalar>&
  getBuffers () const
  {
    return buffers_;
  }

  /** \brief Sets every gradient to 0 (allocating them the first time). */
  void
  zeroGradients ();

  /** \brief Threads used by the matrix products and the element-wise passes (>= 1). The
   * result is bit-identical for a given thread count.
   */
  void
  setNumberOfThreads (int threads)
  {
    threads_ = threads < 1 ? 1 : threads;
  }
  int
  getNumberOfThreads () const
  {
    return threads_;
  }

  /** \brief Data-parallel training: each process runs forward and backward on its part of
   * the batch, and reduce adds the batch-norm sums of all processes, so that every process
   * normalises with the statistics of the whole batch, as one process with the whole batch
   * would. Empty (the default): one process.
   */
  void
  setBatchReducer (BatchReducer<Scalar> reduce)
  {
    reduce_ = std::move (reduce);
  }

  /** \brief Inference on one cloud (points x 3) with running batch-norm statistics, on the
   * given number of threads; keeps no intermediate results. The cloud is embedded in blocks
   * of at most getInferenceChunk () points, a thread to a block, so that memory beyond the
   * input and the embedding stays at threads x chunk x the widest layer whatever the cloud's
   * size; the result does not depend on the threads. Returns false (PCL_ERROR) on an empty or
   * non-finite cloud.
   */
  bool
  embed (const Matrix& points, Matrix& embedding, int threads = 1) const;

  /** \brief Inference on a batch of clouds stacked in points (cloud b in rows offsets[b] to
   * offsets[b + 1] - 1), each pooled on its own: the embeddings embed gives each cloud, with
   * the blocks of all clouds shared among the threads (the frame choice's turned samples, a
   * block each with the default chunk). Returns false
   * (PCL_ERROR) on bad offsets, an empty cloud or non-finite points.
   */
  bool
  embed (const Matrix& points, const std::vector<int>& offsets, Matrix& embedding, int threads = 1) const;

  /** \brief Points per block of embed (default 512: 2 MB a thread with the default widths);
   * at least 1. A cloud of more points is pooled over its blocks, then each block is
   * embedded again, so the per-point MLP runs twice for it; the result is the same up to
   * rounding.
   */
  void
  setInferenceChunk (std::size_t points)
  {
    inference_chunk_ = points < 1 ? 1 : points;
  }
  std::size_t
  getInferenceChunk () const
  {
    return inference_chunk_;
  }

  /** \brief Training forward pass over a batch of clouds with batch statistics (over all
   * points of the batch for per-point layers, over the clouds for global layers); updates
   * the running statistics (momentum 0.1, unbiased variance, as PyTorch). Needs at least
   * two clouds when there are global layers. Returns false (PCL_ERROR) on bad input.
   */
  bool
  forward (const Matrix& points, const std::vector<int>& offsets, Tape& tape);

  /** \brief Backward pass of the last forward: adds the parameter gradients of
   * d_embedding (points x embedding_size) to getGradients(); when d_points is given it
   * receives the gradient with respect to the input coordinates. Works in the tape's
   * memory, so a tape serves one backward pass.
   */
  void
  backward (Tape& tape, const Matrix& d_embedding, Matrix* d_points = nullptr);

  /** \brief Floating-point operations of the matrix products of one forward pass. */
  double
  forwardFlops (std::size_t points, std::size_t clouds) const;

  /** \brief Floating-point operations of the matrix products of one backward pass without
   * the input gradient.
   */
  double
  backwardFlops (std::size_t points, std::size_t clouds) const;

private:
  struct LayerSlots
  {
    int in, out;
    std::size_t weight, bias, scale, shift;  // offsets into parameters_
    std::size_t mean, var;                   // offsets into buffers_
  };

  LinearView<Scalar>
  linear (const LayerSlots& slots) const;
  LinearGrad<Scalar>
  linearGrad (const LayerSlots& slots);
  BatchNormView<Scalar>
  batchNorm (const LayerSlots& slots) const;
  BatchNormGrad<Scalar>
  batchNormGrad (const LayerSlots& slots);
  BatchNormStats<Scalar>
  runningStats (const LayerSlots& slots);

  /** \brief The training forward pass into the tape (forward without the running statistics). */
  void
  run (const Matrix& points, const std::vector<int>& offsets, Tape& tape, int threads) const;

  // The three parts of the forward pass, shared by run and embed (block by block). Without a
  // tape, layer l writes into outputs[l] (the per-point layers, then the head's).
  static Matrix&
  layerOutput (std::size_t layer, BatchNormCache<Scalar>* cache, std::vector<Matrix>& outputs);
  const Matrix*
  activate (const LayerSlots& slots, Matrix& z, BatchNormCache<Scalar>* cache, int threads) const;
  /** \brief The local support directions (first width x 3, row-major) in the parameters. */
  Eigen::Map<const RowMatrixT<Scalar>>
  localDirections () const;
  /** \brief The first layer's local support of the clouds of offsets (points x first width),
   * with the winners in the tape when there is one; empty without local support.
   */
  void
  localTerm (const Matrix& points, const std::vector<int>& offsets, Tape* tape, Matrix& support, int threads) const;
  /** \brief The per-point MLP; the last per-point feature (in outputs or the tape). support:
   * localTerm's rows of these points (ignored without local support).
   */
  const Matrix&
  pointLayers (const Matrix& points, const Matrix& support, Tape* tape, std::vector<Matrix>& outputs,
               int threads) const;
  /** \brief The global MLP on the pooled features (one row per cloud), times the first head
   * layer's weights for the global part.
   */
  void
  globalLayers (const Matrix& pooled, Tape* tape, Matrix& head_global, int threads) const;
  /** \brief The head on [features | global] of the clouds of offsets, then the normalised
   * output layer.
   */
  void
  headLayers (const Matrix& features, const std::vector<int>& offsets, const Matrix& head_global, Tape* tape,
              std::vector<Matrix>& outputs, Matrix& embedding, int threads) const;

  /** \brief Validates a batch; needs_batch_stats adds the training-mode size rules. */
  bool
  checkInput (const Matrix& points, const std::vector<int>& offsets, bool needs_batch_stats) const;

  PointNetConfig config_;
  std::vector<LayerSlots> point_slots_, global_slots_, head_slots_;
  LayerSlots output_slots_;
  std::size_t local_weight_ = 0;  // offset of the local support directions, when local_radius > 0
  std::vector<Scalar> parameters_, gradients_, buffers_;
  int threads_ = 1;
  std::size_t inference_chunk_ = 512;
  BatchReducer<Scalar> reduce_;
};

}  // namespace symmatch
}  // namespace pcl
