#include "common/atomic_file.h"
#include "common/byte_stream.h"
#include "common/checksum.h"
#include "common/whole_file.h"
#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/nn/principal_frame.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

namespace pcl {
namespace symmatch {

namespace {

static_assert (std::numeric_limits<float>::is_iec559 && sizeof (float) == 4,
               "the model file stores floats as IEEE-754 binary32 bit patterns");

constexpr char kMagic[8] = {'S', 'Y', 'M', 'M', 'A', 'T', 'C', 'H'};
// Version 2 adds the reference embeddings of a PRINCIPAL_FRAME model, version 3 their turned
// ones too; a model without them is written as version 1, byte for byte as before. Version 4,
// for a network with local support only, adds its radius to the header and always holds both
// reference sections (empty or not).
constexpr std::uint32_t kVersion = 1;
constexpr std::uint32_t kReferenceVersion = 2;
constexpr std::uint32_t kTurnedReferenceVersion = 3;
constexpr std::uint32_t kLocalSupportVersion = 4;
constexpr std::size_t kHeaderSizeOffset = 12;
// Caps the architecture lists so that a corrupted header cannot describe absurd networks.
constexpr std::uint32_t kMaxLayers = 64;
constexpr std::uint32_t kMaxWidth = 65536;  // as PointNetConfig::isValid

constexpr const char* kListNames[3] = {"per-point", "global", "head"};

/** \brief The three width lists of PointNetConfig in file order (names in kListNames). */
template <typename Config>
auto
widthLists (Config& config)
{
  return std::array{&config.point_widths, &config.global_widths, &config.head_widths};
}

/** \brief Parameter and buffer counts implied by a valid config, computed without
 * allocating, by the network's own walk of its layers.
 */
struct Layout
{
  std::uint64_t parameters = 0, buffers = 0;
};

Layout
layoutOf (const PointNetConfig& config)
{
  Layout layout;
  config.forEachLayer ([&] (PointNetConfig::Stage stage, std::uint64_t in, std::uint64_t out) {
    if (stage == PointNetConfig::Stage::LOCAL) {  // directions only
      layout.parameters += in * out;
      return;
    }
    const bool hidden = stage != PointNetConfig::Stage::OUTPUT;
    layout.parameters += in * out + out + (hidden ? 2 * out : 0);
    layout.buffers += hidden ? 2 * out : 0;
  });
  return layout;
}

/** \brief Everything loadModel requires of a model's content; shared by loading and
 * saving so that every saved file loads.
 */
bool
checkContents (const PointNetConfig& config, const InputNormalization& normalization,
               const std::vector<float>& parameters, const std::vector<float>& buffers,
               const std::vector<float>& reference, const std::vector<float>& turned, std::string& error)
{
  const auto lists = widthLists (config);
  for (std::size_t l = 0; l < lists.size (); ++l)
    if (lists[l]->size () > kMaxLayers) {
      error = std::string ("the ") + kListNames[l] + " MLP has " + std::to_string (lists[l]->size ()) +
              " layers, the model format allows at most " + std::to_string (kMaxLayers);
      return false;
    }
  std::string reason;
  if (!config.isValid (reason)) {
    error = "invalid architecture: " + reason;
    return false;
  }
  if (!normalization.isValid (reason)) {
    error = reason;
    return false;
  }
  const Layout layout = layoutOf (config);
  if (parameters.size () != layout.parameters) {
    error = "parameter count " + std::to_string (parameters.size ()) + " does not match the architecture (" +
            std::to_string (layout.parameters) + ")";
    return false;
  }
  if (buffers.size () != layout.buffers) {
    error = "buffer count " + std::to_string (buffers.size ()) + " does not match the architecture (" +
            std::to_string (layout.buffers) + ")";
    return false;
  }
  for (std::size_t i = 0; i < parameters.size (); ++i)
    if (!std::isfinite (parameters[i])) {
      error = "parameter " + std::to_string (i) + " is not finite";
      return false;
    }
  for (std::size_t i = 0; i < buffers.size (); ++i)
    if (!std::isfinite (buffers[i])) {
      error = "batch-norm running statistic " + std::to_string (i) + " is not finite";
      return false;
    }
  const bool chooses_frames = normalization.mode == InputNormalization::Mode::PRINCIPAL_FRAME;
  if (chooses_frames != !reference.empty ()) {
    error = chooses_frames ? "the model normalises into the principal frame but has no reference embeddings"
                           : "the model has reference embeddings but does not normalise into the principal frame";
    return false;
  }
  if (reference.size () % std::size_t (config.embedding_size) != 0) {
    error = "the reference holds " + std::to_string (reference.size ()) + " values, not rows of " +
            std::to_string (config.embedding_size);
    return false;
  }
  for (std::size_t i = 0; i < reference.size (); ++i)
    if (!std::isfinite (reference[i])) {
      error = "reference value " + std::to_string (i) + " is not finite";
      return false;
    }
  // The turned reference holds the reference's points in each of the other turns.
  const std::size_t other_turns = principalFrameTurns ().size () - 1;
  if (!turned.empty () && turned.size () != other_turns * reference.size ()) {
    error = "the turned reference holds " + std::to_string (turned.size ()) + " values, not " +
            std::to_string (other_turns) + " times the reference's " + std::to_string (reference.size ());
    return false;
  }
  for (std::size_t i = 0; i < turned.size (); ++i)
    if (!std::isfinite (turned[i])) {
      error = "turned reference value " + std::to_string (i) + " is not finite";
      return false;
    }
  // Each hidden layer holds its running means, then its running variances.
  std::size_t offset = 0;
  for (const auto* list : lists)
    for (int width : *list) {
      for (std::size_t i = offset + width; i < offset + 2 * std::size_t (width); ++i)
        if (buffers[i] < 0.0f) {
          error = "batch-norm running variance " + std::to_string (i) + " is negative";
          return false;
        }
      offset += 2 * std::size_t (width);
    }
  return true;
}

/** \brief Reads a count followed by that many u32 widths. */
bool
readWidths (ByteReader& reader, const char* name, std::vector<std::uint32_t>& widths, std::string& error)
{
  std::uint32_t count;
  if (!reader.u32 (count, (std::string (name) + " layer count").c_str ()))
    return false;
  if (count > kMaxLayers) {
    error = std::string ("the ") + name + " MLP has " + std::to_string (count) +
            " layers, the model format allows at most " + std::to_string (kMaxLayers);
    return false;
  }
  widths.resize (count);
  for (auto& width : widths)
    if (!reader.u32 (width, (std::string (name) + " widths").c_str ()))
      return false;
  return true;
}

/** \brief A u32 width of the file as the config's int; values beyond the cap, which int
 * might not hold, are rejected here with isValid's wording.
 */
bool
toWidth (std::uint32_t value, const char* name, int& width, std::string& error)
{
  if (value > kMaxWidth) {
    error = std::string ("invalid architecture: ") + name + " " + std::to_string (value) + " is outside [1, 65536]";
    return false;
  }
  width = static_cast<int> (value);
  return true;
}

std::vector<float>
decodeFloats (const char* data, std::size_t offset, std::size_t count)
{
  std::vector<float> values (count);
  for (std::size_t i = 0; i < count; ++i)
    values[i] = ByteReader::decodeF32 (data + offset + 4 * i);
  return values;
}

/** \brief A matrix's values, row after row. */
std::vector<float>
rowValues (const Eigen::MatrixXf& matrix)
{
  std::vector<float> values (std::size_t (matrix.size ()));
  Eigen::Map<Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> (values.data (), matrix.rows (),
                                                                                     matrix.cols ()) = matrix;
  return values;
}

}  // namespace

std::string
serializeModel (const EmbeddingModel& model)
{
  const PointNet<float>& network = model.getNetwork ();
  const PointNetConfig& config = network.getConfig ();
  const std::vector<float>& parameters = network.getParameters ();
  const std::vector<float>& buffers = network.getBuffers ();
  const std::vector<float> reference = rowValues (model.getReference ());
  const std::vector<float> turned = rowValues (model.getTurnedReference ());
  const std::size_t widths = config.point_widths.size () + config.global_widths.size () + config.head_widths.size ();
  const bool local = config.local_radius > 0.0f;
  ByteWriter writer (52 + 4 * widths + 28 +
                     4 * (parameters.size () + buffers.size () + reference.size () + turned.size ()));
  writer.raw (kMagic, sizeof kMagic);
  writer.u32 (local                ? kLocalSupportVersion
              : reference.empty () ? kVersion
              : turned.empty ()    ? kReferenceVersion
                                   : kTurnedReferenceVersion);
  writer.u32 (0);  // header size, patched once the header is written
  for (const auto* list : widthLists (config)) {
    writer.u32 (static_cast<std::uint32_t> (list->size ()));
    for (int width : *list)
      writer.u32 (static_cast<std::uint32_t> (width));
  }
  writer.u32 (static_cast<std::uint32_t> (config.embedding_size));
  writer.u32 (static_cast<std::uint32_t> (model.getNormalization ().mode));
  writer.f32 (model.getNormalization ().target_rms);
  if (local)
    writer.f32 (config.local_radius);
  writer.patchU32 (kHeaderSizeOffset, static_cast<std::uint32_t> (writer.bytes ().size ()));
  writer.u64 (parameters.size ());
  for (float value : parameters)
    writer.f32 (value);
  writer.u64 (buffers.size ());
  for (float value : buffers)
    writer.f32 (value);
  for (const std::vector<float>* section : {&reference, &turned})
    if (local || !section->empty ()) {
      writer.u64 (section->size ());
      for (float value : *section)
        writer.f32 (value);
    }
  writer.u32 (crc32 (writer.bytes ().data (), writer.bytes ().size ()));
  return std::move (writer.bytes ());
}

EmbeddingModel::Ptr
deserializeModel (const char* data, std::size_t size, std::string& error)
{
  if (size == 0) {
    error = "empty file";
    return nullptr;
  }
  // Magic and version first: a file of another kind or version is not "corrupted".
  if (std::memcmp (data, kMagic, std::min (size, sizeof kMagic)) != 0) {
    error = "not a pcl_symmatch model file";
    return nullptr;
  }
  ByteReader reader (data, size, error);
  std::uint32_t version, header_size;
  if (!reader.skip (sizeof kMagic, "magic") || !reader.u32 (version, "format version"))
    return nullptr;
  if (version < kVersion || version > kLocalSupportVersion) {
    error = "model format version " + std::to_string (version) + ", this build reads " + std::to_string (kVersion) +
            " to " + std::to_string (kLocalSupportVersion);
    return nullptr;
  }

  // Walk the structure to find the checksum; every count is checked against the bytes left
  // before anything is allocated.
  std::array<std::vector<std::uint32_t>, 3> raw_widths;
  std::uint32_t embedding_size, mode, rms_bits, radius_bits = 0;
  if (!reader.u32 (header_size, "header size"))
    return nullptr;
  for (std::size_t l = 0; l < raw_widths.size (); ++l)
    if (!readWidths (reader, kListNames[l], raw_widths[l], error))
      return nullptr;
  if (!reader.u32 (embedding_size, "embedding size") || !reader.u32 (mode, "normalisation mode") ||
      !reader.u32 (rms_bits, "normalisation scale"))
    return nullptr;
  if (version >= kLocalSupportVersion && !reader.u32 (radius_bits, "local radius"))
    return nullptr;
  const std::size_t header_end = reader.position ();
  std::uint64_t counts[4] = {0, 0, 0, 0};
  std::size_t offsets[4] = {0, 0, 0, 0};
  const char* count_names[4] = {"parameter", "buffer", "reference value", "turned reference value"};
  const int sections = version >= kLocalSupportVersion ? 4 : int (version) + 1;
  for (int s = 0; s < sections; ++s) {
    if (!reader.u64 (counts[s], (std::string (count_names[s]) + " count").c_str ()))
      return nullptr;
    if (counts[s] > reader.remaining () / 4) {
      error = "truncated or corrupted (the file declares " + std::to_string (counts[s]) + " " + count_names[s] +
              "s but only " + std::to_string (reader.remaining ()) + " bytes remain)";
      return nullptr;
    }
    offsets[s] = reader.position ();
    reader.skip (4 * counts[s], count_names[s]);  // cannot fail, checked above
  }
  const std::size_t checksum_offset = reader.position ();
  std::uint32_t checksum;
  if (!reader.u32 (checksum, "checksum"))
    return nullptr;
#ifndef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
  if (checksum != crc32 (data, checksum_offset)) {
    error = "corrupted (checksum mismatch)";
    return nullptr;
  }
#endif
  if (reader.remaining () != 0) {
    error = std::to_string (reader.remaining ()) + " trailing bytes after the checksum";
    return nullptr;
  }

  // The bytes are as written; now check that they describe a valid model.
  if (header_size != header_end) {
    error = "header size field says " + std::to_string (header_size) + " bytes, the header has " +
            std::to_string (header_end);
    return nullptr;
  }
  PointNetConfig config;
  const auto lists = widthLists (config);
  for (std::size_t l = 0; l < lists.size (); ++l) {
    lists[l]->resize (raw_widths[l].size ());
    const std::string name = std::string (kListNames[l]) + " width";
    for (std::size_t i = 0; i < raw_widths[l].size (); ++i)
      if (!toWidth (raw_widths[l][i], name.c_str (), (*lists[l])[i], error))
        return nullptr;
  }
  if (!toWidth (embedding_size, "embedding size", config.embedding_size, error))
    return nullptr;
  std::memcpy (&config.local_radius, &radius_bits, sizeof radius_bits);
  if (version >= kLocalSupportVersion && !(config.local_radius > 0.0f)) {
    error = "a version 4 model file whose local radius is not positive";
    return nullptr;
  }
  InputNormalization normalization;
  normalization.mode = static_cast<InputNormalization::Mode> (mode);
  std::memcpy (&normalization.target_rms, &rms_bits, sizeof rms_bits);
  std::vector<float> parameters = decodeFloats (data, offsets[0], counts[0]);
  std::vector<float> buffers = decodeFloats (data, offsets[1], counts[1]);
  const std::vector<float> reference = decodeFloats (data, offsets[2], counts[2]);
  const std::vector<float> turned = decodeFloats (data, offsets[3], counts[3]);
  if (((version == kReferenceVersion || version == kTurnedReferenceVersion) && reference.empty ()) ||
      (version == kTurnedReferenceVersion && turned.empty ())) {
    error = "a version " + std::to_string (version) + " model file without " +
            (reference.empty () ? "reference" : "turned reference") + " embeddings";
    return nullptr;
  }
  if (!checkContents (config, normalization, parameters, buffers, reference, turned, error))
    return nullptr;

  // checkContents bounded the network by the file size; only now is it built, on the
  // decoded values themselves.
  const std::size_t parameter_count = parameters.size (), buffer_count = buffers.size ();
  auto model = std::make_shared<EmbeddingModel> (PointNet<float> (config, std::move (parameters), std::move (buffers)),
                                                 normalization);
  const PointNet<float>& network = model->getNetwork ();
  // Both walk PointNetConfig::forEachLayer; the check keeps a change to one side's counting from misplacing weights.
  if (network.getConfig () != config || network.getParameters ().size () != parameter_count ||
      network.getBuffers ().size () != buffer_count) {
    error = "internal error: the network's parameter layout differs from the model format's";
    return nullptr;
  }
  const auto rows = [&config] (const std::vector<float>& values) {
    return Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> (
        values.data (), Eigen::Index (values.size () / std::size_t (config.embedding_size)), config.embedding_size);
  };
  model->setReference (rows (reference));
  model->setTurnedReference (rows (turned));
  return model;
}

EmbeddingModel::Ptr
deserializeModel (const std::string& bytes, std::string& error)
{
  return deserializeModel (bytes.data (), bytes.size (), error);
}

bool
saveModel (const EmbeddingModel& model, const std::string& path, std::string& error)
{
  if (path.empty ()) {
    error = "empty model file path";
    return false;
  }
  const PointNet<float>& network = model.getNetwork ();
  std::string reason;
  for (const Eigen::MatrixXf* rows : {&model.getReference (), &model.getTurnedReference ()})
    if (rows->size () > 0 && rows->cols () != model.getEmbeddingSize ()) {
      error = "refusing to save a model whose reference rows have " + std::to_string (rows->cols ()) +
              " values, not the embedding size " + std::to_string (model.getEmbeddingSize ());
      return false;
    }
  if (!checkContents (network.getConfig (), model.getNormalization (), network.getParameters (), network.getBuffers (),
                      rowValues (model.getReference ()), rowValues (model.getTurnedReference ()), reason)) {
    error = "refusing to save a model that could not be loaded: " + reason;
    return false;
  }
  return replaceFileContents (path, serializeModel (model), error);
}

EmbeddingModel::Ptr
loadModel (const std::string& path, std::string& error)
{
  MappedFile file;
  if (!file.open (path, error)) {
    error = "'" + path + "': " + error;
    return nullptr;
  }
  EmbeddingModel::Ptr model = deserializeModel (file.data (), file.size (), error);
  if (!model)
    error = "'" + path + "': " + error;
  return model;
}

}  // namespace symmatch
}  // namespace pcl
