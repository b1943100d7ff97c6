#pragma once

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace pcl {
namespace symmatch {

/** \brief The extension of path with its dot, in lower case (".off" for "a/B.OFF"), empty
 * without one: file formats are chosen by it without regard to case.
 */
inline std::string
lowercaseExtension (const std::filesystem::path& path)
{
  std::string extension = path.extension ().string ();
  std::transform (extension.begin (), extension.end (), extension.begin (),
                  [] (unsigned char c) { return static_cast<char> (std::tolower (c)); });
  return extension;
}

}  // namespace symmatch
}  // namespace pcl
