#pragma once

#include "io/reader_support.h"

#include <Eigen/Core>

#include <string_view>
#include <vector>

// The readers of the shape formats: each parses the whole content of a file into the points
// of cloud, which it only appends to; false with the reason reported.
namespace pcl {
namespace symmatch {
namespace detail {

/** \brief PCD (point cloud data, PCL's own format: ascii, binary or binary_compressed). */
bool
readPcd (Reporter& report, std::string_view bytes, Cloud& cloud);

/** \brief PLY (Stanford polygon format: ascii, binary_little_endian or binary_big_endian):
 * the vertex element.
 */
bool
readPly (Reporter& report, std::string_view bytes, Cloud& cloud);

/** \brief OBJ: the 'v' lines, in order; every other statement is skipped. */
bool
readObj (Reporter& report, std::string_view bytes, Cloud& cloud);

/** \brief OFF: "[ST][C][N]OFF", "nv nf ne" (on the same line or the next), nv vertex
 * lines, nf face lines "k i_1 ... i_k [colour]"; '#' starts a comment. Faces are always
 * checked; with triangles, they are also kept, fan-triangulated, and must then be proper
 * polygons (at least 3 distinct vertices).
 */
bool
readOffMesh (Reporter& report, std::string_view bytes, Cloud& cloud, std::vector<Eigen::Vector3i>* triangles);

/** \brief readOffMesh without keeping the faces. */
bool
readOff (Reporter& report, std::string_view bytes, Cloud& cloud);

}  // namespace detail
}  // namespace symmatch
}  // namespace pcl
