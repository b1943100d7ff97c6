#pragma once

#include <string>

namespace pcl {
namespace symmatch {

/** \brief Opens path for reading if it is a regular file, without blocking: O_NONBLOCK keeps
 * a FIFO from waiting for a writer at the open, and fstat then refuses it, as it refuses
 * directories and devices. Returns the descriptor (close it), or -1 with error set to a
 * reason that does not name the path: "cannot open: <system reason>" or "cannot read: not
 * a regular file".
 */
int
openRegularFile (const std::string& path, std::string& error);

/** \brief The whole content of the regular file at path in bytes (empty for an empty file).
 * Refuses what openRegularFile refuses, at once. Returns false with error set to a reason
 * that does not name the path (callers prefix it): openRegularFile's, or "cannot read:
 * <system reason>"; bytes is then unspecified.
 */
bool
readWholeFile (const std::string& path, std::string& bytes, std::string& error);

}  // namespace symmatch
}  // namespace pcl
