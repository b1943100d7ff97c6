#pragma once
// What the programs write and report: output files, and a map's error against the truth.

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

namespace pcl {
namespace symmatch {
namespace program {

/** \brief False with a one-line error when path's folder does not exist, so that a typo is
 * found before the work rather than after it.
 */
bool
checkOutputFolder (const std::string& path);

/** \brief Writes text to path atomically; false with a one-line error. */
bool
writeTextFile (const std::string& path, const std::string& text);

/** \brief With a truth file, prints the mean Euclidean error of map on target. */
bool
reportError (const std::string& truth_path, const pcl::PointCloud<pcl::PointXYZ>& target, const std::vector<int>& map,
             const char* what);

/** \brief Writes the map and the picture where asked (empty path: not asked). */
bool
writeOutputs (const std::string& map_path, const std::vector<int>& map, const std::string& picture_path,
              const pcl::PointCloud<pcl::PointXYZRGB>& picture);

}  // namespace program
}  // namespace symmatch
}  // namespace pcl
