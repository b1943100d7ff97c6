#pragma once

#include <pcl/symmatch/embedding_model.h>

#include <cstddef>
#include <string>

namespace pcl {
namespace symmatch {

/** \brief The versioned binary model file (format version 1, described byte by byte in
 * doc/model_format.md): architecture, input normalisation, parameters and batch-norm
 * running statistics, little-endian on every platform, closed by a CRC-32.
 *
 * Loading validates the whole file before it builds a model, so a damaged or hostile file
 * yields a one-line reason and no model, never a crash, a huge allocation or a half-loaded
 * network. Nothing here prints; failures are reported through the error string.
 */

/** \brief The model file's bytes. Never fails; a model that loadModel would reject (see
 * saveModel) gives bytes that deserializeModel rejects.
 */
std::string
serializeModel (const EmbeddingModel& model);

/** \brief Parses and validates the bytes of a model file (any input, e.g. from a fuzzer).
 * Returns nullptr with error set to a one-line reason when anything is wrong: too short or
 * truncated, bad magic, unsupported version, checksum mismatch, invalid architecture or
 * normalisation, parameter or buffer counts that do not match the architecture,
 * non-finite values, negative running variances, trailing bytes.
 */
EmbeddingModel::Ptr
deserializeModel (const std::string& bytes, std::string& error);

/** \brief deserializeModel of the size bytes at data (a mapped file, a buffer of the
 * caller's).
 */
EmbeddingModel::Ptr
deserializeModel (const char* data, std::size_t size, std::string& error);

/** \brief Writes the model to path atomically: a temporary file in the same directory
 * (path + ".tmp.XXXXXX") is written, flushed, fsync'ed and renamed over path, so path
 * holds either its previous content or the complete new model. A new file gets mode
 * 0644, a replaced file keeps its mode. Refuses a model that loadModel would reject
 * (non-finite values, negative running variances, invalid normalisation, more than 64
 * layers in one MLP). Returns false with error set to a one-line reason; path is then
 * left as it was and no temporary file remains.
 */
bool
saveModel (const EmbeddingModel& model, const std::string& path, std::string& error);

/** \brief Reads and validates a model file (see deserializeModel). Returns nullptr with
 * error set to a one-line reason (prefixed by the path) on any failure; a directory, FIFO or
 * device is refused at once, without waiting for a writer. The file is read by mapping it,
 * and must not be truncated while it loads (saveModel replaces a file whole).
 */
EmbeddingModel::Ptr
loadModel (const std::string& path, std::string& error);

}  // namespace symmatch
}  // namespace pcl
