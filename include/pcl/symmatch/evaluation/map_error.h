#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief Mean Euclidean distance, on the target, between where a map sends each point and
 * where the ground truth sends it, over the points the map matches (entries >= 0). A quick
 * measure for shapes in one frame; geodesic errors are the measure of record. Returns false
 * with a one-line reason when the maps and the target disagree in size or range, or when the
 * map matches no point.
 */
bool
euclideanMapError (const pcl::PointCloud<pcl::PointXYZ>& target, const std::vector<int>& map,
                   const std::vector<int>& truth, double& mean_error, std::string& error);

}  // namespace symmatch
}  // namespace pcl
