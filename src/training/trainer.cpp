#include "common/byte_stream.h"
#include "common/checksum.h"
#include "common/random.h"
#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/training/trainer.h>
#include <pcl/symmatch/training/training_pair_sampler.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace pcl {
namespace symmatch {

namespace {

constexpr char kStateMagic[8] = {'S', 'Y', 'M', 'T', 'R', 'A', 'I', 'N'};
constexpr std::uint32_t kStateVersion = 1;

/** \brief The shortest text that reads back as value: "0.3", not "0.29999999999999999". */
std::string
formatNumber (double value)
{
  char text[32];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf (text, sizeof text, "%.*g", precision, value);
    if (std::strtod (text, nullptr) == value)
      break;
  }
  return text;
}

/** \brief The shapes' names and coordinates: a run resumed on other data is refused. */
std::uint32_t
shapesKey (const std::vector<TrainingShape>& shapes)
{
  std::uint32_t key = 0;
  for (const TrainingShape& shape : shapes) {
    key = crc32 (shape.name.data (), shape.name.size (), key);
    // Only a second dataset's shapes add it, so that a one-dataset run keeps its key.
    if (shape.dataset != 0)
      key = crc32 (reinterpret_cast<const char*> (&shape.dataset), sizeof shape.dataset, key);
    for (const pcl::PointXYZ& p : shape.vertices)
      key = crc32 (reinterpret_cast<const char*> (p.data), 3 * sizeof (float), key);
  }
  return key;
}

/** \brief A model's weights, its parameters and batch-norm running statistics, into another's. */
void
copyWeights (const EmbeddingModel& from, EmbeddingModel& to)
{
  to.getNetwork ().getParameters () = from.getNetwork ().getParameters ();
  to.getNetwork ().getBuffers () = from.getNetwork ().getBuffers ();
}

}  // namespace

std::string
TrainerOptions::describe () const
{
  return std::string ("objective ") + objectiveName (loss.objective) + ", nn_loss " + matchLossName (loss.match_loss) +
         ", gamma " + formatNumber (loss.gamma) + ", tau " + formatNumber (loss.tau) + ", comm_rows " +
         std::to_string (loss.comm_rows) + ", flip_axis " + std::to_string (loss.flip_axis) + ", pairs " +
         std::to_string (pairs) + ", points " + std::to_string (points) + ", lr " + formatNumber (learning_rate) +
         ", cosine " + std::to_string (cosine_iterations) + ", subsampling " +
         subsamplingName (augmentation.subsampling) +
         // Named only where it can act, so that the other runs' descriptions (and checkpoints) stay as they were.
         (augmentation.subsampling == Subsampling::SURFACE ? ", uneven " + formatNumber (augmentation.uneven) : "") +
         ", noise " + formatNumber (augmentation.noise) + ", outliers " + formatNumber (augmentation.outliers) +
         ", scale " + formatNumber (augmentation.scale) + ", rotation " + formatNumber (augmentation.rotation) +
         ", mirror " + formatNumber (augmentation.mirror) +
         (augmentation.mirror_truth == MirrorTruth::NEAREST ? std::string (", mirror_truth nearest") : "") +
         (augmentation.partial > 0 ? ", partial " + formatNumber (augmentation.partial) : "") +
         (loss.turn_weight > 0
              ? ", turn " + formatNumber (loss.turn_weight) + ", turn_margin " + formatNumber (loss.turn_margin)
              : "") +
         ", seed " + std::to_string (seed) + ", threads " + std::to_string (threads);
}

bool
TrainerOptions::check (std::string& error) const
{
  if (pairs < 1 || points < 2) {
    error = "need at least 1 pair and 2 points per cloud";
    return false;
  }
  if (!(learning_rate > 0) || !std::isfinite (learning_rate)) {
    error = "the learning rate must be a positive number";
    return false;
  }
  if (!(loss.tau > 0) || !std::isfinite (loss.tau) || !(loss.gamma >= 0) || !std::isfinite (loss.gamma)) {
    error = "tau must be positive and gamma non-negative";
    return false;
  }
  if (!(loss.turn_weight >= 0) || !std::isfinite (loss.turn_weight) || !(loss.turn_margin >= 0) ||
      !std::isfinite (loss.turn_margin)) {
    error = "the turn loss's weight and margin must be non-negative numbers";
    return false;
  }
  if (threads < 0) {
    error = "threads must be 0 (all cores) or more";
    return false;
  }
  if (augmentation.mirror_truth == MirrorTruth::NEAREST &&
      (loss.objective == Objective::SUP || loss.objective == Objective::NN_NNSYM)) {
    error = std::string ("the mirror-nearest truth stands in for symmetry ground truth in mirrored clouds only, and "
                         "objective ") +
            objectiveName (loss.objective) + " needs the ground truth itself";
    return false;
  }
  return checkAugmentation (augmentation, error);
}

Trainer::Trainer (const TrainerOptions& options, const PointNetConfig& config, const InputNormalization& normalization)
: options_ (options), model_ (config, normalization), step_ (model_.getNetwork (), options.loss, options.seed + 1),
  adam_ (model_.getNetwork ().getParameters ().size (),
         [&] {
           Adam<float>::Options adam;
           adam.learning_rate = options.learning_rate;
           return adam;
         }()),
  random_ (std::make_unique<Random> (options.seed + 2))
{
  // The count actually used is part of the result, so it is what the options record.
  if (options_.threads == 0)
    options_.threads = omp_get_max_threads ();
  model_.getNetwork ().initialize (options.seed);
  model_.getNetwork ().setNumberOfThreads (options_.threads);
  end_pair_ = std::size_t (options_.pairs);
}

Trainer::~Trainer () = default;

bool
Trainer::setDataParallel (int rank, int size, BatchReducer<float> reduce, std::string& error)
{
  if (size < 1 || rank < 0 || rank >= size || size > options_.pairs) {
    error = "rank " + std::to_string (rank) + " of " + std::to_string (size) +
            " processes: needs 0 <= rank < processes <= pairs (" + std::to_string (options_.pairs) + ")";
    return false;
  }
  first_pair_ = std::size_t (rank) * std::size_t (options_.pairs) / std::size_t (size);
  end_pair_ = std::size_t (rank + 1) * std::size_t (options_.pairs) / std::size_t (size);
  step_.setDataParallel (first_pair_, std::size_t (options_.pairs), std::move (reduce));
  return true;
}

bool
Trainer::needsSymmetry () const
{
  return options_.loss.objective == Objective::SUP || options_.loss.objective == Objective::NN_NNSYM;
}

bool
Trainer::setShapes (std::vector<TrainingShape> shapes, std::string& error)
{
  if (shapes.size () < 2) {
    error = "training needs at least 2 shapes, got " + std::to_string (shapes.size ());
    return false;
  }
  std::vector<std::vector<std::size_t>> members = datasetMembers (shapes);
  for (const std::vector<std::size_t>& dataset : members)
    if (dataset.size () < 2) {
      error = "pairs are drawn within a dataset, and the dataset of shape " + shapes[dataset[0]].name +
              " has no other shape";
      return false;
    }
  orientTrainingShapes (shapes);
  // The mirror reflects x of the model's input: the principal frame is turned as the shape's
  // orientation says, the centroid frame keeps the data's own axes.
  if (options_.augmentation.mirror_truth == MirrorTruth::NEAREST)
    voteMirrorSymmetry (shapes, model_.getNormalization ().mode == InputNormalization::Mode::PRINCIPAL_FRAME);
  if (needsSymmetry () || options_.augmentation.mirror > 0)
    for (const TrainingShape& shape : shapes)
      if (shape.symmetric_vertex.size () != shape.vertices.size ()) {
        error = (needsSymmetry () ? std::string ("objective ") + objectiveName (options_.loss.objective)
                                  : std::string ("mirror augmentation")) +
                " needs symmetry ground truth, and shape " + shape.name + " has none";
        return false;
      }
  if (options_.augmentation.partial > 0)
    for (const TrainingShape& shape : shapes)
      if (shape.triangles.empty ()) {
        error = "partial clouds are cut from the shapes' surfaces, and shape " + shape.name + " has no triangles";
        return false;
      }
  if (options_.augmentation.rotation > 0 &&
      model_.getNormalization ().mode == InputNormalization::Mode::PRINCIPAL_FRAME) {
    error = "rotation augmentation has no effect on a model that normalises into the principal frame";
    return false;
  }
  if (options_.loss.turn_weight > 0 && model_.getNormalization ().mode != InputNormalization::Mode::PRINCIPAL_FRAME) {
    error = "the turn loss teaches a choice among the turns of the principal frame, and this model keeps the "
            "clouds' own axes (-frame principal)";
    return false;
  }
  shapes_ = std::move (shapes);
  dataset_members_ = std::move (members);
  member_position_.assign (shapes_.size (), {0, 0});
  for (std::size_t d = 0; d < dataset_members_.size (); ++d)
    for (std::size_t k = 0; k < dataset_members_[d].size (); ++k)
      member_position_[dataset_members_[d][k]] = {d, k};
  reference_current_ = false;
  return true;
}

void
Trainer::refreshReference () const
{
  if (reference_current_ || model_.getNormalization ().mode != InputNormalization::Mode::PRINCIPAL_FRAME ||
      shapes_.empty ())
    return;
  // Each shape's points in every turn, each turn a cloud of its own; the turn its orientation
  // gives is the reference, the others the turned reference.
  const std::size_t count = std::min (shapes_.size (), reference_shapes);
  std::vector<Eigen::MatrixXf> right, turned;
  for (std::size_t i = 0; i < count; ++i) {
    const TrainingShape& shape = shapes_[i * shapes_.size () / count];
    const int n = int (shape.vertices.size ());
    Random random (i);
    const std::vector<int> picked = random.sampleWithoutReplacement (n, std::min (n, reference_points));
    Eigen::MatrixXf points (Eigen::Index (picked.size ()), 3), embedding;
    for (std::size_t k = 0; k < picked.size (); ++k)
      points.row (Eigen::Index (k)) = shape.vertices[std::size_t (picked[k])].getVector3fMap ().transpose ();
    // Training shapes are finite and have an extent (makeTrainingShape), so neither fails.
    std::vector<InputTransform> candidates;
    model_.getNormalization ().candidates (points, candidates);
    const std::size_t oriented = orientedCandidate (candidates, shape.orientation);
    for (std::size_t c = 0; c < candidates.size (); ++c) {
      model_.getNetwork ().embed (candidates[c].apply (points), embedding, options_.threads);
      (c == oriented ? right : turned).push_back (embedding);
    }
  }
  const auto stacked = [this] (const std::vector<Eigen::MatrixXf>& parts) {
    Eigen::Index rows = 0;
    for (const Eigen::MatrixXf& part : parts)
      rows += part.rows ();
    Eigen::MatrixXf out (rows, model_.getEmbeddingSize ());
    rows = 0;
    for (const Eigen::MatrixXf& part : parts) {
      out.middleRows (rows, part.rows ()) = part;
      rows += part.rows ();
    }
    return out;
  };
  model_.setReference (stacked (right));
  model_.setTurnedReference (stacked (turned));
  reference_current_ = true;
}

bool
Trainer::setInitialModel (const EmbeddingModel& model, std::string& error)
{
  if (iteration_ > 0) {
    error = "the initial model is set before the first iteration";
    return false;
  }
  if (!(model.getNormalization () == model_.getNormalization ())) {
    error = "the initial model normalises its input otherwise than this run";
    return false;
  }
  // A model without local support grows it: its function, and directions a hundredth of
  // their initial size, large enough for their gradients to pick neighbours apart.
  constexpr float kGrownLocalScale = 0.01f;
  if (model.getNetwork ().getConfig () == model_.getNetwork ().getConfig ())
    copyWeights (model, model_);
  else if (!model_.getNetwork ().growFrom (model.getNetwork (), kGrownLocalScale)) {
    error = "the initial model's network (embedding size " + std::to_string (model.getEmbeddingSize ()) +
            ", local radius " + formatNumber (model.getNetwork ().getConfig ().local_radius) +
            ") differs from this run's (embedding size " + std::to_string (model_.getEmbeddingSize ()) +
            ", local radius " + formatNumber (model_.getNetwork ().getConfig ().local_radius) + ")";
    return false;
  }
  reference_current_ = false;
  return true;
}

bool
Trainer::step (LossValues& values, std::string& error)
{
  if (shapes_.size () < 2) {
    error = "no training shapes";
    return false;
  }
  // Every process draws every pair, so that all draw the same random stream.
  std::vector<TrainingPair<float>> batch (std::size_t (options_.pairs));
  for (TrainingPair<float>& pair : batch) {
    const std::size_t x = random_->uniformIndex (shapes_.size ());
    const auto [dataset, position] = member_position_[x];
    const std::vector<std::size_t>& members = dataset_members_[dataset];
    std::size_t other = random_->uniformIndex (members.size () - 1);
    other += other >= position;
    const std::size_t y = members[other];
    if (!makeTrainingPair (shapes_[x], shapes_[y], options_.points, options_.augmentation, model_.getNormalization (),
                           needsSymmetry (), *random_, pair, error)) {
      error = shapes_[x].name + " -> " + shapes_[y].name + ": " + error;
      return false;
    }
  }
  batch.erase (batch.begin () + std::ptrdiff_t (end_pair_), batch.end ());
  batch.erase (batch.begin (), batch.begin () + std::ptrdiff_t (first_pair_));
  adam_.setLearningRate (getLearningRate ());
  if (!step_.step (batch, adam_, values) || !std::isfinite (values.total)) {
    error = "training step " + std::to_string (iteration_ + 1) + " failed (non-finite loss or gradient)";
    return false;
  }
  ++iteration_;
  reference_current_ = false;
  return true;
}

double
Trainer::getLearningRate () const
{
  const std::uint64_t length = options_.cosine_iterations;
  if (length == 0)
    return options_.learning_rate;
  if (iteration_ >= length)
    return 0.0;
  return options_.learning_rate * 0.5 * (1.0 + std::cos (M_PI * double (iteration_) / double (length)));
}

bool
Trainer::recordValidation (double error)
{
  if (!(error < best_error_))
    return false;
  best_error_ = error;
  best_iteration_ = iteration_;
  best_model_ = serializeModel (getModel ());
  return true;
}

EmbeddingModel::Ptr
Trainer::getBestModel () const
{
  std::string error;
  EmbeddingModel::Ptr best = best_model_.empty () ? nullptr : deserializeModel (best_model_, error);
  return best ? best : std::make_shared<EmbeddingModel> (getModel ());
}

std::string
Trainer::serializeState () const
{
  ByteWriter writer;
  writer.raw (kStateMagic, sizeof kStateMagic);
  writer.u32 (kStateVersion);
  writer.string (options_.describe ());
  writer.u32 (shapesKey (shapes_));
  writer.u64 (iteration_);
  writer.string (serializeModel (getModel ()));
  writer.u64 (adam_.getStep ());
  writer.floats (adam_.getFirstMoment ());
  writer.floats (adam_.getSecondMoment ());
  for (const Random* random : {static_cast<const Random*> (random_.get ()), &step_.getRandom ()})
    for (int i = 0; i < 4; ++i)
      writer.u64 (random->getState ()[i]);
  writer.f64 (best_error_);
  writer.u64 (best_iteration_);
  writer.string (best_model_);
  return writer.bytes ();
}

bool
Trainer::deserializeState (const std::string& bytes, std::string& error)
{
  ByteReader reader (bytes, error);
  std::uint32_t version, key;
  std::string description, model_bytes, best_model;
  std::uint64_t iteration, adam_step, best_iteration, states[2][4];
  std::vector<float> first, second;
  double best_error;
  if (bytes.compare (0, sizeof kStateMagic, kStateMagic, sizeof kStateMagic) != 0) {
    error = "not a training state";
    return false;
  }
  reader.skip (sizeof kStateMagic, "magic");
  if (!reader.u32 (version, "version"))
    return false;
  if (version != kStateVersion) {
    error =
        "training state version " + std::to_string (version) + ", this program reads " + std::to_string (kStateVersion);
    return false;
  }
  if (!reader.string (description, "options") || !reader.u32 (key, "shapes key") ||
      !reader.u64 (iteration, "iteration") || !reader.string (model_bytes, "model") ||
      !reader.u64 (adam_step, "optimiser step") || !reader.floats (first, "first moment") ||
      !reader.floats (second, "second moment"))
    return false;
  for (auto& state : states)
    for (std::uint64_t& word : state)
      if (!reader.u64 (word, "random state"))
        return false;
  if (!reader.f64 (best_error, "best error") || !reader.u64 (best_iteration, "best iteration") ||
      !reader.string (best_model, "best model"))
    return false;
  if (reader.remaining () != 0) {
    error = std::to_string (reader.remaining ()) + " trailing bytes";
    return false;
  }
  if (description != options_.describe ()) {
    // The description comes from the file: shown printable, so that the error stays one line.
    error = "the run had other options (" + printableText (description, 400) + "; now: " + options_.describe () + ")";
    return false;
  }
  if (key != shapesKey (shapes_)) {
    error = "the run trained on other shapes";
    return false;
  }
  const EmbeddingModel::Ptr model = deserializeModel (model_bytes, error);
  if (!model)
    return false;
  std::string best_error_text;
  if (model->getNetwork ().getConfig () != model_.getNetwork ().getConfig () ||
      !(model->getNormalization () == model_.getNormalization ()) ||
      first.size () != model_.getNetwork ().getParameters ().size () || second.size () != first.size () ||
      (!best_model.empty () && !deserializeModel (best_model, best_error_text))) {
    error = "the state's network differs from this run's";
    return false;
  }
  const auto finite = [] (float value) { return std::isfinite (value); };
  if (!std::all_of (first.begin (), first.end (), finite) || !std::all_of (second.begin (), second.end (), finite) ||
      std::any_of (second.begin (), second.end (), [] (float value) { return value < 0; }) || std::isnan (best_error)) {
    error = "the optimiser state is damaged (non-finite moments, a negative second moment or a NaN error)";
    return false;
  }
  copyWeights (*model, model_);
  reference_current_ = false;
  adam_.setStep (adam_step);
  adam_.getFirstMoment () = std::move (first);
  adam_.getSecondMoment () = std::move (second);
  random_->setState (states[0]);
  step_.getRandom ().setState (states[1]);
  iteration_ = iteration;
  best_error_ = best_error;
  best_iteration_ = best_iteration;
  best_model_ = std::move (best_model);
  return true;
}

}  // namespace symmatch
}  // namespace pcl
