// Fuzz target: the model file reader (deserializeModel). In a fuzzing build the checksum is
// not verified, so mutated files reach the validation behind it.
#include <pcl/symmatch/model_file.h>

#include "fuzz_input.h"

#include <string>

using namespace pcl::symmatch;

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
  const std::string bytes (reinterpret_cast<const char*> (data), size);
  std::string error;
  const EmbeddingModel::Ptr model = deserializeModel (bytes, error);
  if (!model) {
    fuzz::checkReason (error);
    return 0;
  }
  // A model that loads is the model its bytes describe (up to the unchecked checksum) ...
  const std::string written = serializeModel (*model);
  if (written.size () != bytes.size () || written.compare (0, size - 4, bytes, 0, size - 4) != 0)
    fuzz::violated ("a model that loads writes back the bytes it was read from");
  // ... and runs. (Finite weights may still overflow, so finite embeddings are not promised.)
  Eigen::MatrixXf points (5, 3), embedding;
  points << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
  if (!model->embed (points, embedding) || embedding.rows () != 5 || embedding.cols () != model->getEmbeddingSize ())
    fuzz::violated ("a model that loads embeds points");
  return 0;
}
