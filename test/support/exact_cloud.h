#pragma once

#include "common/random.h"

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <cstdint>

namespace pcl {
namespace symmatch {
namespace test {

/** \brief Points whose coordinates are multiples of 1/8, so that every text format holds
 * them exactly.
 */
inline pcl::PointCloud<pcl::PointXYZ>
exactCloud (std::size_t size, std::uint64_t seed)
{
  Random random (seed);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (std::size_t i = 0; i < size; ++i) {
    auto coordinate = [&random] { return (static_cast<float> (random.uniformIndex (257)) - 128.0f) / 8.0f; };
    const float x = coordinate (), y = coordinate (), z = coordinate ();
    cloud.push_back (pcl::PointXYZ (x, y, z));
  }
  return cloud;
}

}  // namespace test
}  // namespace symmatch
}  // namespace pcl
