// Fuzz target: a training checkpoint's state (Trainer::deserializeState, what -resume reads
// once the checkpoint's checksum matches), restored into a small run.
#include "fuzz_input.h"
#include "small_run.h"

#include <string>

using namespace pcl::symmatch;

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
  static const std::vector<TrainingShape> shapes = fuzz::smallRunShapes ();
  const std::unique_ptr<Trainer> trainer = fuzz::smallRun (shapes);
  const std::string before = trainer->serializeState ();
  const std::string bytes (reinterpret_cast<const char*> (data), size);
  std::string error;
  if (!trainer->deserializeState (bytes, error)) {
    fuzz::checkReason (error);
    if (trainer->serializeState () != before)
      fuzz::violated ("a refused state leaves the run unchanged");
    return 0;
  }
  // (The fuzzed model's checksum is not verified, so compare a second restoration.)
  const std::string restored = trainer->serializeState ();
  const std::unique_ptr<Trainer> again = fuzz::smallRun (shapes);
  if (!again->deserializeState (restored, error) || again->serializeState () != restored)
    fuzz::violated ("a restored run's state restores to itself", error);
  // The restored run trains on.
  LossValues values;
  if (!trainer->step (values, error))
    fuzz::checkReason (error);
  return 0;
}
