#pragma once

#include <functional>
#include <string>

namespace pcl {
namespace symmatch {

/** \brief Replaces the file at path atomically: fill writes a temporary file in the same
 * directory (through the descriptor, or by its name), which is synced and renamed over path;
 * on any failure the temporary file is removed and a previous file at path stays as it was.
 * A new file gets mode 0644, a replaced one keeps its mode. fill sets the reason when it fails.
 */
bool
replaceFile (const std::string& path,
             const std::function<bool (int fd, const std::string& temp_path, std::string& error)>& fill,
             std::string& error);

/** \brief replaceFile with bytes as the new contents. */
bool
replaceFileContents (const std::string& path, const std::string& bytes, std::string& error);

/** \brief Writes all of bytes to fd (path names it in the error). */
bool
writeAll (int fd, const std::string& bytes, const std::string& path, std::string& error);

}  // namespace symmatch
}  // namespace pcl
