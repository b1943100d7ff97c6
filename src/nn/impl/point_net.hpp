#pragma once

#include "common/random.h"
#include "nn/impl/layers.hpp"
#include "nn/impl/local_support.hpp"
#include <pcl/symmatch/nn/point_net.h>

#include <pcl/console/print.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>

namespace pcl {
namespace symmatch {

template <typename Scalar>
PointNet<Scalar>::PointNet (const PointNetConfig& config) : PointNet (config, {}, {})
{}

template <typename Scalar>
PointNet<Scalar>::PointNet (const PointNetConfig& config, std::vector<Scalar> parameters, std::vector<Scalar> buffers)
: config_ (config)
{
  std::string reason;
  bool given = !parameters.empty () || !buffers.empty ();
  if (!config_.isValid (reason)) {
    PCL_ERROR ("[pcl::symmatch::PointNet::PointNet] invalid architecture: %s; using the default\n", reason.c_str ());
    config_ = PointNetConfig ();
    given = false;
  }
  std::size_t parameter_count = 0, buffer_count = 0;
  auto add_layer = [&] (int in, int out, bool hidden) {
    LayerSlots slots{in, out, 0, 0, 0, 0, 0, 0};
    slots.weight = parameter_count;
    parameter_count += std::size_t (in) * out;
    slots.bias = parameter_count;
    parameter_count += out;
    if (hidden) {
      slots.scale = parameter_count;
      parameter_count += out;
      slots.shift = parameter_count;
      parameter_count += out;
      slots.mean = buffer_count;
      buffer_count += out;
      slots.var = buffer_count;
      buffer_count += out;
    }
    return slots;
  };
  config_.forEachLayer ([&] (PointNetConfig::Stage stage, std::uint64_t in, std::uint64_t out) {
    switch (stage) {
    case PointNetConfig::Stage::POINT:
      point_slots_.push_back (add_layer (int (in), int (out), true));
      break;
    case PointNetConfig::Stage::GLOBAL:
      global_slots_.push_back (add_layer (int (in), int (out), true));
      break;
    case PointNetConfig::Stage::HEAD:
      head_slots_.push_back (add_layer (int (in), int (out), true));
      break;
    case PointNetConfig::Stage::OUTPUT:
      output_slots_ = add_layer (int (in), int (out), false);
      break;
    case PointNetConfig::Stage::LOCAL:
      local_weight_ = parameter_count;
      parameter_count += std::size_t (in * out);
      break;
    }
  });
  if (given && (parameters.size () != parameter_count || buffers.size () != buffer_count)) {
    PCL_ERROR ("[pcl::symmatch::PointNet::PointNet] %zu parameters and %zu buffers given, the architecture has %zu "
               "and %zu; initialising instead\n",
               parameters.size (), buffers.size (), parameter_count, buffer_count);
    given = false;
  }
  if (given) {
    parameters_ = std::move (parameters);
    buffers_ = std::move (buffers);
    return;
  }
  parameters_.assign (parameter_count, Scalar (0));
  buffers_.assign (buffer_count, Scalar (0));
  initialize (0);
}

template <typename Scalar>
void
PointNet<Scalar>::initialize (std::uint64_t seed)
{
  Random random (seed);
  auto init_layer = [&] (const LayerSlots& slots, bool hidden) {
    const double bound = 1.0 / std::sqrt (double (slots.in));
    for (std::size_t i = 0; i < std::size_t (slots.in) * slots.out; ++i)
      parameters_[slots.weight + i] = Scalar (random.uniform (-bound, bound));
    for (int i = 0; i < slots.out; ++i)
      parameters_[slots.bias + i] = Scalar (random.uniform (-bound, bound));
    if (hidden)
      for (int i = 0; i < slots.out; ++i) {
        parameters_[slots.scale + i] = Scalar (1);
        parameters_[slots.shift + i] = Scalar (0);
        buffers_[slots.mean + i] = Scalar (0);
        buffers_[slots.var + i] = Scalar (1);
      }
  };
  for (const auto& slots : point_slots_)
    init_layer (slots, true);
  for (const auto& slots : global_slots_)
    init_layer (slots, true);
  for (const auto& slots : head_slots_)
    init_layer (slots, true);
  init_layer (output_slots_, false);
  if (config_.local_radius > 0.0f) {
    // Directions drawn as the first layer's weights, which see the same coordinates.
    const double bound = 1.0 / std::sqrt (3.0);
    for (std::size_t i = 0; i < std::size_t (3) * point_slots_.front ().out; ++i)
      parameters_[local_weight_ + i] = Scalar (random.uniform (-bound, bound));
  }
  gradients_.clear ();  // allocated by the first zeroGradients or backward
}

template <typename Scalar>
bool
PointNet<Scalar>::growFrom (const PointNet<Scalar>& other, Scalar local_scale)
{
  PointNetConfig without = config_;
  without.local_radius = 0.0f;
  if (config_.local_radius <= 0.0f || other.config_ != without)
    return false;
  std::copy (other.parameters_.begin (), other.parameters_.end (), parameters_.begin ());
  buffers_ = other.buffers_;
  for (std::size_t i = local_weight_; i < parameters_.size (); ++i)
    parameters_[i] *= local_scale;
  zeroGradients ();
  return true;
}

template <typename Scalar>
void
PointNet<Scalar>::zeroGradients ()
{
  gradients_.assign (parameters_.size (), Scalar (0));
}

template <typename Scalar>
LinearView<Scalar>
PointNet<Scalar>::linear (const LayerSlots& s) const
{
  return {Eigen::Map<const RowMatrixT<Scalar>> (parameters_.data () + s.weight, s.out, s.in),
          Eigen::Map<const VectorT<Scalar>> (parameters_.data () + s.bias, s.out)};
}

template <typename Scalar>
LinearGrad<Scalar>
PointNet<Scalar>::linearGrad (const LayerSlots& s)
{
  return {Eigen::Map<RowMatrixT<Scalar>> (gradients_.data () + s.weight, s.out, s.in),
          Eigen::Map<VectorT<Scalar>> (gradients_.data () + s.bias, s.out)};
}

template <typename Scalar>
BatchNormView<Scalar>
PointNet<Scalar>::batchNorm (const LayerSlots& s) const
{
  return {Eigen::Map<const VectorT<Scalar>> (parameters_.data () + s.scale, s.out),
          Eigen::Map<const VectorT<Scalar>> (parameters_.data () + s.shift, s.out)};
}

template <typename Scalar>
BatchNormGrad<Scalar>
PointNet<Scalar>::batchNormGrad (const LayerSlots& s)
{
  return {Eigen::Map<VectorT<Scalar>> (gradients_.data () + s.scale, s.out),
          Eigen::Map<VectorT<Scalar>> (gradients_.data () + s.shift, s.out)};
}

template <typename Scalar>
BatchNormStats<Scalar>
PointNet<Scalar>::runningStats (const LayerSlots& s)
{
  return {Eigen::Map<VectorT<Scalar>> (buffers_.data () + s.mean, s.out),
          Eigen::Map<VectorT<Scalar>> (buffers_.data () + s.var, s.out)};
}

template <typename Scalar>
bool
PointNet<Scalar>::checkInput (const Matrix& points, const std::vector<int>& offsets, bool needs_batch_stats) const
{
  if (points.cols () != 3) {
    PCL_ERROR ("[pcl::symmatch::PointNet::checkInput] points must have 3 columns (x, y, z), got %d\n",
               int (points.cols ()));
    return false;
  }
  if (offsets.size () < 2 || offsets.front () != 0 || offsets.back () != points.rows ()) {
    PCL_ERROR ("[pcl::symmatch::PointNet::checkInput] cloud offsets must run from 0 to the number of points (%d)\n",
               int (points.rows ()));
    return false;
  }
  for (std::size_t b = 1; b < offsets.size (); ++b)
    if (offsets[b] <= offsets[b - 1]) {
      PCL_ERROR ("[pcl::symmatch::PointNet::checkInput] cloud %d of the batch is empty\n", int (b - 1));
      return false;
    }
  if (!points.allFinite ()) {
    PCL_ERROR ("[pcl::symmatch::PointNet::checkInput] the input has non-finite coordinates\n");
    return false;
  }
  const std::size_t clouds = offsets.size () - 1;
  if (needs_batch_stats && !global_slots_.empty () && clouds < 2) {
    PCL_ERROR (
        "[pcl::symmatch::PointNet::checkInput] training needs at least 2 clouds per batch for the global batch norm\n");
    return false;
  }
  if (needs_batch_stats && points.rows () < 2) {
    PCL_ERROR ("[pcl::symmatch::PointNet::checkInput] training needs at least 2 points per batch for batch norm\n");
    return false;
  }
  return true;
}

template <typename Scalar>
bool
PointNet<Scalar>::embed (const Matrix& points, Matrix& embedding, int threads) const
{
  return embed (points, {0, int (points.rows ())}, embedding, threads);
}

template <typename Scalar>
bool
PointNet<Scalar>::embed (const Matrix& points, const std::vector<int>& offsets, Matrix& embedding, int threads) const
{
  if (!checkInput (points, offsets, false))
    return false;
  threads = threads < 1 ? 1 : threads;
  // Inference is per point but for the max-pool. Every cloud is cut into blocks of at most a
  // chunk of points, and each thread embeds one block at a time with products of its own, so
  // that memory beyond the input, its local support and the embedding stays at threads x chunk
  // x the widest layer, a block's layers stay in its core's cache, and no product waits for
  // another thread. A cloud of one block is embedded in one pass; a larger one is pooled over
  // its blocks first, then each block is embedded again with its cloud's global feature (the
  // per-point MLP run twice: a sixth more work with the default widths).
  struct Block
  {
    Eigen::Index begin, rows;
    int cloud;
    bool alone;  // the cloud's only block
  };
  const int clouds = int (offsets.size ()) - 1;
  const Eigen::Index chunk = Eigen::Index (inference_chunk_);
  std::vector<Block> blocks;
  for (int b = 0; b < clouds; ++b) {
    const Eigen::Index begin = offsets[std::size_t (b)], end = offsets[std::size_t (b) + 1];
    for (Eigen::Index first = begin; first < end; first += chunk)
      blocks.push_back ({first, std::min (chunk, end - first), b, end - begin <= chunk});
  }
  Matrix support;
  localTerm (points, offsets, nullptr, support, threads);
  const Eigen::Index width = point_slots_.back ().out, count = Eigen::Index (blocks.size ());
  Matrix block_max (count, width), head_global (clouds, head_slots_.front ().out);
  embedding.resize (points.rows (), config_.embedding_size);
  // pass (true) pools every block and embeds the clouds of one block; pass (false) embeds
  // the blocks of the other clouds with their clouds' global features.
  const auto pass = [&] (bool pooling) {
#pragma omp parallel num_threads(threads)
    {
      // Each layer's output keeps its memory from one block to the next (equal blocks reuse it):
      // fresh memory costs its first touch, which on some machines is most of a layer's time.
      Matrix block_points, block_support, global, part;
      std::vector<Matrix> outputs (point_slots_.size () + head_slots_.size ());
#pragma omp for schedule(dynamic)
      for (Eigen::Index i = 0; i < count; ++i) {
        const Block& block = blocks[std::size_t (i)];
        if (!pooling && block.alone)
          continue;
        block_points = points.middleRows (block.begin, block.rows);
        if (support.size () > 0)
          block_support = support.middleRows (block.begin, block.rows);
        const Matrix& features = pointLayers (block_points, block_support, nullptr, outputs, 1);
        if (pooling) {
          block_max.row (i) = features.colwise ().maxCoeff ();
          if (!block.alone)
            continue;
          globalLayers (block_max.row (i), nullptr, global, 1);
        }
        else
          global = head_global.row (block.cloud);
        headLayers (features, {0, int (block.rows)}, global, nullptr, outputs, part, 1);
        embedding.middleRows (block.begin, block.rows) = part;
      }
    }
  };
  pass (true);
  if (std::all_of (blocks.begin (), blocks.end (), [] (const Block& block) { return block.alone; }))
    return true;
  Matrix pooled = Matrix::Constant (clouds, width, -std::numeric_limits<Scalar>::infinity ()), global;
  for (Eigen::Index i = 0; i < count; ++i)
    pooled.row (blocks[std::size_t (i)].cloud) =
        pooled.row (blocks[std::size_t (i)].cloud).cwiseMax (block_max.row (i));
  // Cloud by cloud, as a cloud of one block gets its global feature: a cloud's embedding
  // does not depend on the batch it is in.
  for (int b = 0; b < clouds; ++b) {
    globalLayers (pooled.row (b), nullptr, global, 1);
    head_global.row (b) = global;
  }
  pass (false);
  return true;
}

template <typename Scalar>
bool
PointNet<Scalar>::forward (const Matrix& points, const std::vector<int>& offsets, Tape& tape)
{
  if (!checkInput (points, offsets, true))
    return false;
  run (points, offsets, tape, threads_);
  auto update = [this] (const std::vector<LayerSlots>& slots, const std::vector<BatchNormCache<Scalar>>& caches) {
    for (std::size_t l = 0; l < slots.size (); ++l) {
      BatchNormStats<Scalar> running = runningStats (slots[l]);
      updateRunningStats (caches[l], running);
    }
  };
  update (point_slots_, tape.point_layers);
  update (global_slots_, tape.global_layers);
  update (head_slots_, tape.head_layers);
  return true;
}

template <typename Scalar>
typename PointNet<Scalar>::Matrix&
PointNet<Scalar>::layerOutput (std::size_t layer, BatchNormCache<Scalar>* cache, std::vector<Matrix>& outputs)
{
  return cache ? cache->normalized : outputs[layer];
}

template <typename Scalar>
const typename PointNet<Scalar>::Matrix*
PointNet<Scalar>::activate (const LayerSlots& s, Matrix& z, BatchNormCache<Scalar>* cache, int threads) const
{
  const LinearView<Scalar> layer = linear (s);
  if (cache) {
    batchNormReluForward (layer.bias, batchNorm (s), *cache, threads, reduce_);
    return &cache->activation;
  }
  batchNormReluInference (z, layer.bias, batchNorm (s),
                          Eigen::Map<const VectorT<Scalar>> (buffers_.data () + s.mean, s.out),
                          Eigen::Map<const VectorT<Scalar>> (buffers_.data () + s.var, s.out), threads);
  return &z;
}

template <typename Scalar>
Eigen::Map<const RowMatrixT<Scalar>>
PointNet<Scalar>::localDirections () const
{
  return Eigen::Map<const RowMatrixT<Scalar>> (parameters_.data () + local_weight_, point_slots_.front ().out, 3);
}

template <typename Scalar>
void
PointNet<Scalar>::localTerm (const Matrix& points, const std::vector<int>& offsets, Tape* tape, Matrix& support,
                             int threads) const
{
  if (config_.local_radius <= 0.0f) {
    support.resize (0, 0);
    return;
  }
  localSupport (points, offsets, Scalar (config_.local_radius), localDirections (), support,
                tape ? &tape->local_argmax : nullptr, threads);
}

template <typename Scalar>
const typename PointNet<Scalar>::Matrix&
PointNet<Scalar>::pointLayers (const Matrix& points, const Matrix& support, Tape* tape, std::vector<Matrix>& outputs,
                               int threads) const
{
  const Matrix* x = &points;
  for (std::size_t l = 0; l < point_slots_.size (); ++l) {
    BatchNormCache<Scalar>* c = tape ? &tape->point_layers[l] : nullptr;
    Matrix& z = layerOutput (l, c, outputs);
    linearForward (*x, linear (point_slots_[l]), z, threads, false);
    if (l == 0 && config_.local_radius > 0.0f)
      z += support;
    x = activate (point_slots_[l], z, c, threads);
  }
  return *x;
}

template <typename Scalar>
void
PointNet<Scalar>::globalLayers (const Matrix& pooled, Tape* tape, Matrix& head_global, int threads) const
{
  Matrix global = pooled;  // one row per cloud
  for (std::size_t l = 0; l < global_slots_.size (); ++l) {
    BatchNormCache<Scalar>* c = tape ? &tape->global_layers[l] : nullptr;
    Matrix z;
    Matrix& out = c ? c->normalized : z;
    linearForward (global, linear (global_slots_[l]), out, threads, false);
    global = *activate (global_slots_[l], out, c, threads);
  }
  // The first head layer sees [feature | global]: its global part is computed once per cloud.
  const LayerSlots& first = head_slots_.front ();
  head_global.resize (global.rows (), first.out);
  multiply (global, linear (first).weight.rightCols (global.cols ()).transpose (), head_global, Scalar (1), Scalar (0),
            threads);
}

template <typename Scalar>
void
PointNet<Scalar>::headLayers (const Matrix& features, const std::vector<int>& offsets, const Matrix& head_global,
                              Tape* tape, std::vector<Matrix>& outputs, Matrix& embedding, int threads) const
{
  const LayerSlots& first = head_slots_.front ();
  BatchNormCache<Scalar>* c0 = tape ? &tape->head_layers[0] : nullptr;
  const std::size_t first_layer = point_slots_.size ();
  Matrix& z0 = layerOutput (first_layer, c0, outputs);
  z0.resize (features.rows (), first.out);
  multiply (features, linear (first).weight.leftCols (features.cols ()).transpose (), z0, Scalar (1), Scalar (0),
            threads);
  for (std::size_t b = 0; b + 1 < offsets.size (); ++b)
    z0.middleRows (offsets[b], offsets[b + 1] - offsets[b]).rowwise () += head_global.row (Eigen::Index (b));
  const Matrix* x = activate (first, z0, c0, threads);
  for (std::size_t l = 1; l < head_slots_.size (); ++l) {
    BatchNormCache<Scalar>* c = tape ? &tape->head_layers[l] : nullptr;
    Matrix& z = layerOutput (first_layer + l, c, outputs);
    linearForward (*x, linear (head_slots_[l]), z, threads, false);
    x = activate (head_slots_[l], z, c, threads);
  }
  Matrix local_raw;
  Matrix& raw = tape ? tape->raw : local_raw;
  linearForward (*x, linear (output_slots_), raw, threads);
  normalizeRows (raw, embedding);
}

template <typename Scalar>
void
PointNet<Scalar>::run (const Matrix& points, const std::vector<int>& offsets, Tape& tape, int threads) const
{
  const int clouds = int (offsets.size ()) - 1;
  tape.offsets = offsets;
  tape.points = points;
  tape.point_layers.resize (point_slots_.size ());
  tape.global_layers.resize (global_slots_.size ());
  tape.head_layers.resize (head_slots_.size ());
  // Every layer writes into the tape, whose matrices keep their memory from one step to the
  // next; outputs are inference's.
  Matrix support;
  std::vector<Matrix> outputs;
  localTerm (points, offsets, &tape, support, threads);
  const Matrix& features = pointLayers (points, support, &tape, outputs, threads);  // pooled, and seen by the head
  const Eigen::Index local_width = features.cols ();
  tape.pooled.resize (clouds, local_width);
  tape.argmax.resize (clouds, local_width);
#pragma omp parallel for num_threads(threads) schedule(static)
  for (Eigen::Index c = 0; c < local_width; ++c)
    for (int b = 0; b < clouds; ++b) {
      Eigen::Index row;
      tape.pooled (b, c) = features.col (c).segment (offsets[b], offsets[b + 1] - offsets[b]).maxCoeff (&row);
      tape.argmax (b, c) = int (offsets[b] + row);
    }
  Matrix head_global;
  globalLayers (tape.pooled, &tape, head_global, threads);
  headLayers (features, offsets, head_global, &tape, outputs, tape.embedding, threads);
}

template <typename Scalar>
void
PointNet<Scalar>::backward (Tape& tape, const Matrix& d_embedding, Matrix* d_points)
{
  // Every gradient goes into the tape's memory of the same shape: the gradient w.r.t. a
  // layer's activation replaces that activation once the next layer's weight gradient has
  // used it, and batchNormReluBackward turns it into the gradient w.r.t. z in place.
  if (gradients_.size () != parameters_.size ())
    zeroGradients ();
  const std::vector<int>& offsets = tape.offsets;
  const int clouds = int (offsets.size ()) - 1;
  const auto backward_hidden = [&] (const LayerSlots& s, BatchNormCache<Scalar>& cache) -> Matrix& {
    BatchNormGrad<Scalar> bn_grad = batchNormGrad (s);
    batchNormReluBackward (cache, batchNorm (s), bn_grad, threads_, reduce_);
    return cache.normalized;
  };

  Matrix d_raw;
  normalizeRowsBackward (tape.raw, tape.embedding, d_embedding, d_raw);
  {
    Matrix& head_out = tape.head_layers.back ().activation;
    LinearGrad<Scalar> grad = linearGrad (output_slots_);
    linearBackward (head_out, d_raw, linear (output_slots_), grad, &head_out, threads_);
  }
  for (std::size_t l = head_slots_.size () - 1; l > 0; --l) {
    const Matrix& dz = backward_hidden (head_slots_[l], tape.head_layers[l]);
    Matrix& input = tape.head_layers[l - 1].activation;
    LinearGrad<Scalar> grad = linearGrad (head_slots_[l]);
    linearBackward (input, dz, linear (head_slots_[l]), grad, &input, threads_, false);
  }

  // First head layer: split the gradient between the per-point and the per-cloud input.
  Matrix& features = tape.point_layers.back ().activation;
  const Matrix& global = global_slots_.empty () ? tape.pooled : tape.global_layers.back ().activation;
  const Eigen::Index local_width = features.cols ();
  Matrix d_global (clouds, global.cols ());
  {
    const LayerSlots& first = head_slots_.front ();
    const Matrix& dz = backward_hidden (first, tape.head_layers[0]);
    Matrix d_cloud (clouds, first.out);
    for (int b = 0; b < clouds; ++b)
      d_cloud.row (b) = dz.middleRows (offsets[b], offsets[b + 1] - offsets[b]).colwise ().sum ();
    const LinearView<Scalar> layer = linear (first);
    LinearGrad<Scalar> grad = linearGrad (first);
    multiply (dz.transpose (), features, grad.weight.leftCols (local_width), Scalar (1), Scalar (1), threads_);
    multiply (d_cloud.transpose (), global, grad.weight.rightCols (global.cols ()), Scalar (1), Scalar (1), threads_);
    multiply (dz, layer.weight.leftCols (local_width), features, Scalar (1), Scalar (0), threads_);
    multiply (d_cloud, layer.weight.rightCols (global.cols ()), d_global, Scalar (1), Scalar (0), threads_);
  }

  for (std::size_t l = global_slots_.size (); l-- > 0;) {
    BatchNormCache<Scalar>& cache = tape.global_layers[l];
    cache.activation = d_global;
    const Matrix& dz = backward_hidden (global_slots_[l], cache);
    const Matrix& input = l > 0 ? tape.global_layers[l - 1].activation : tape.pooled;
    LinearGrad<Scalar> grad = linearGrad (global_slots_[l]);
    linearBackward (input, dz, linear (global_slots_[l]), grad, &d_global, threads_, false);
  }

  // Max-pool: each cloud's gradient goes to the point that won the pool.
#pragma omp parallel for num_threads(threads_) schedule(static)
  for (Eigen::Index c = 0; c < local_width; ++c)
    for (int b = 0; b < clouds; ++b)
      features (tape.argmax (b, c), c) += d_global (b, c);

  for (std::size_t l = point_slots_.size (); l-- > 0;) {
    const Matrix& dz = backward_hidden (point_slots_[l], tape.point_layers[l]);
    LinearGrad<Scalar> grad = linearGrad (point_slots_[l]);
    if (l > 0) {
      Matrix& input = tape.point_layers[l - 1].activation;
      linearBackward (input, dz, linear (point_slots_[l]), grad, &input, threads_, false);
    }
    else {
      linearBackward (tape.points, dz, linear (point_slots_[l]), grad, d_points, threads_, false);
      if (config_.local_radius > 0.0f) {
        Eigen::Map<RowMatrixT<Scalar>> d_directions (gradients_.data () + local_weight_, point_slots_.front ().out, 3);
        localSupportBackward (tape.points, tape.local_argmax, localDirections (), dz, d_directions, d_points, threads_);
      }
    }
  }
}

template <typename Scalar>
double
PointNet<Scalar>::forwardFlops (std::size_t points, std::size_t clouds) const
{
  const double n = double (points), b = double (clouds);
  double flops = 0;
  for (const auto& s : point_slots_)
    flops += 2 * n * s.in * s.out;
  for (const auto& s : global_slots_)
    flops += 2 * b * s.in * s.out;
  const int local_width = point_slots_.back ().out;
  const LayerSlots& first = head_slots_.front ();
  flops += 2 * n * local_width * first.out + 2 * b * (first.in - local_width) * first.out;
  for (std::size_t l = 1; l < head_slots_.size (); ++l)
    flops += 2 * n * head_slots_[l].in * head_slots_[l].out;
  flops += 2 * n * output_slots_.in * output_slots_.out;
  return flops;
}

template <typename Scalar>
double
PointNet<Scalar>::backwardFlops (std::size_t points, std::size_t clouds) const
{
  // Weight and input gradients each cost one forward product; the first layer has no
  // input gradient.
  const LayerSlots& s = point_slots_.front ();
  return 2 * forwardFlops (points, clouds) - 2 * double (points) * s.in * s.out;
}

}  // namespace symmatch
}  // namespace pcl
