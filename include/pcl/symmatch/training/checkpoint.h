#pragma once

#include <pcl/symmatch/training/trainer.h>

#include <string>

namespace pcl {
namespace symmatch {

/** \brief Writes the trainer's state (Trainer::serializeState) to path with a CRC-32,
 * atomically: the file is written beside path and renamed over it, so that a run killed at
 * any moment, even during the write, leaves the previous checkpoint whole.
 */
bool
saveCheckpoint (const Trainer& trainer, const std::string& path, std::string& error);

/** \brief Restores the trainer from a checkpoint of the same run (same options, network and
 * shapes); a damaged, truncated or foreign file, and a directory, FIFO or device (at once,
 * without waiting for a writer), is refused with a one-line reason and the trainer is left
 * unchanged.
 */
bool
loadCheckpoint (Trainer& trainer, const std::string& path, std::string& error);

}  // namespace symmatch
}  // namespace pcl
