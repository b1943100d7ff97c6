#include "common/atomic_file.h"
#include "common/byte_stream.h"
#include "common/checksum.h"
#include "common/whole_file.h"
#include <pcl/symmatch/training/checkpoint.h>

#include <string>

namespace pcl {
namespace symmatch {

bool
saveCheckpoint (const Trainer& trainer, const std::string& path, std::string& error)
{
  ByteWriter writer;
  writer.bytes () = trainer.serializeState ();
  writer.u32 (crc32 (writer.bytes ().data (), writer.bytes ().size ()));
  return replaceFileContents (path, writer.bytes (), error);
}

bool
loadCheckpoint (Trainer& trainer, const std::string& path, std::string& error)
{
  std::string bytes;
  if (!readWholeFile (path, bytes, error)) {
    error = "'" + path + "': " + error;
    return false;
  }
  if (bytes.size () < 4) {
    error = path + ": not a checkpoint (" + std::to_string (bytes.size ()) + " bytes)";
    return false;
  }
  const std::uint32_t stored = ByteReader::decodeU32 (bytes.data () + bytes.size () - 4);
  bytes.resize (bytes.size () - 4);
  if (stored != crc32 (bytes.data (), bytes.size ())) {
    error = path + ": damaged or not a checkpoint (checksum mismatch)";
    return false;
  }
  if (!trainer.deserializeState (bytes, error)) {
    error = path + ": " + error;
    return false;
  }
  return true;
}

}  // namespace symmatch
}  // namespace pcl
