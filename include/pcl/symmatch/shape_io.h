#pragma once

#include <pcl/symmatch/eigen_abi.h>
// colorByPosition, sideBySide and symmetryColors: the pictures that saveColoredPly writes.
#include <pcl/symmatch/visualization/correspondence_colors.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief File input and output of the command-line programs: shapes in, index maps in and
 * out, coloured pictures out. doc/file_formats.md describes exactly what is read and
 * written, and what is refused.
 *
 * Nothing here prints: every failure is a one-line reason in the error string, naming the
 * file and, for text formats, the line. Readers never crash, hang or allocate from a count
 * that the file's size cannot back, whatever the input; writers replace their file
 * atomically (a temporary file path + ".tmp.XXXXXX" in the same directory is written,
 * fsync'ed and renamed over path), so path holds either its previous content or the
 * complete new file, and no temporary file remains after a failure.
 */

/** \brief Reads the points of a point cloud, or the vertices of a mesh in file order (the
 * order that ground-truth maps index), from a PCD, PLY, OBJ or OFF file chosen by the
 * extension of path (case-insensitive).
 *
 * Every coordinate must be finite. Returns false with error set to a one-line reason on any
 * failure (missing or empty file, unknown extension, malformed header or data, counts that
 * the file cannot hold, truncation, non-numeric or non-finite values, no points); cloud is
 * then left unchanged.
 */
bool
loadShape (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud, std::string& error);

/** \brief Reads a triangle mesh from an OFF file (the extension .off, case-insensitive):
 * its vertices in file order, as loadShape reads them, and its faces, polygons of k > 3
 * vertices fan-triangulated into k - 2 triangles (i_1 i_{j-1} i_j), in file order.
 *
 * Refuses everything loadShape refuses in an OFF file, and also faces of fewer than 3
 * vertices, faces that repeat a vertex, and a file without faces. Returns false with error
 * set to a one-line reason on any failure; vertices and triangles are then left unchanged.
 */
bool
loadMesh (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& vertices, std::vector<Eigen::Vector3i>& triangles,
          std::string& error);

/** \brief Writes a coloured point cloud as a binary PLY file (pcl::io::savePLYFileBinary's
 * layout: float x y z, uchar red green blue), atomically. The file is read back before it
 * replaces path, so a short write is an error. Refuses an empty cloud and non-finite points
 * (loadShape could not read them back). Returns false with error set to a one-line reason;
 * path is then left as it was.
 */
bool
saveColoredPly (const std::string& path, const pcl::PointCloud<pcl::PointXYZRGB>& cloud, std::string& error);

/** \brief The entry of an index map for a point that has no match (doc/file_formats.md). */
constexpr int no_match = -1;

/** \brief Writes an index map as text, atomically: line i holds map[i], a 0-based index in
 * decimal or -1 (no_match), and every line ends with '\n'. Refuses an empty map and other
 * negative entries (loadIndexMap could not read them back). Returns false with error set to
 * a one-line reason; path is then left as it was.
 */
bool
saveIndexMap (const std::string& path, const std::vector<int>& map, std::string& error);

/** \brief Reads an index map written by saveIndexMap: one non-negative decimal integer or
 * -1 (no_match) per line, optional spaces or tabs around it, '\n' or "\r\n" line ends, the
 * last line end optional. Refuses empty files, empty lines, other signs, non-digits, extra
 * tokens and values beyond INT_MAX. Returns false with error set to a one-line reason; map is then left
 * unchanged.
 */
bool
loadIndexMap (const std::string& path, std::vector<int>& map, std::string& error);

}  // namespace symmatch
}  // namespace pcl
