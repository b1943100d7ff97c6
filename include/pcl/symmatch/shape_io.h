#pragma once

#include <pcl/symmatch/eigen_abi.h>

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

/** \brief Writes an index map as text, atomically: line i holds map[i], a 0-based index in
 * decimal, and every line ends with '\n'. Refuses an empty map and negative entries
 * (loadIndexMap could not read them back). Returns false with error set to a one-line
 * reason; path is then left as it was.
 */
bool
saveIndexMap (const std::string& path, const std::vector<int>& map, std::string& error);

/** \brief Reads an index map written by saveIndexMap: one non-negative decimal integer per
 * line, optional spaces or tabs around it, '\n' or "\r\n" line ends, the last line end
 * optional. Refuses empty files, empty lines, signs, non-digits, extra tokens and values
 * beyond INT_MAX. Returns false with error set to a one-line reason; map is then left
 * unchanged.
 */
bool
loadIndexMap (const std::string& path, std::vector<int>& map, std::string& error);

/** \brief A colour in [0.2, 1]^3 for every point of reference, continuous in its position:
 * red, green and blue are x, y and z normalised to the bounding box (an axis of zero extent
 * gives its middle value). Neighbouring points get similar colours, points apart along x
 * (the left/right axis) get different reds. Black, darker than every such colour, is left
 * for points without a match in the pictures below.
 */
void
colorByPosition (const pcl::PointCloud<pcl::PointXYZ>& reference, std::vector<Eigen::Vector3f>& rgb);

/** \brief The picture of a map between two shapes: target coloured by colorByPosition at
 * its place, then source, each point in the colour of the target point that
 * source_to_target matches it to, shifted along +x by 1.2 times the larger x-extent of the
 * two bounding boxes (by 1.2 if both are flat in x), so that two shapes in a common frame
 * stand side by side. A source point without a valid match (its entry missing, negative or
 * not below target.size ()) is black. out holds target.size () + source.size () points,
 * target first.
 */
void
sideBySide (const pcl::PointCloud<pcl::PointXYZ>& source, const pcl::PointCloud<pcl::PointXYZ>& target,
            const std::vector<int>& source_to_target, pcl::PointCloud<pcl::PointXYZRGB>& out);

/** \brief The picture of a left/right symmetry map of one shape (x the left/right axis):
 * the points with x at or right of the centroid keep their colorByPosition colour, and every
 * point left of it takes the colour of the point self_map maps it to (black without a valid
 * match). A correct symmetry map paints each left point in the colour of its mirror image,
 * so the two sides look alike; a map that keeps points on their own side (the identity,
 * say) leaves the left side in its own, different reds, and wrong matches show as patches
 * that break the mirror symmetry. out holds the points of cloud in order.
 */
void
symmetryColors (const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<int>& self_map,
                pcl::PointCloud<pcl::PointXYZRGB>& out);

}  // namespace symmatch
}  // namespace pcl
