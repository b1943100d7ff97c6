#pragma once
// The programs' -zoomout: its options, and the refinement of a map on the shapes' bases.

#include <pcl/symmatch/geometry/laplace_beltrami.h>
#include <pcl/symmatch/matching/zoomout.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <vector>

namespace pcl {
namespace symmatch {
namespace program {

/** \brief The usage lines of -zoomout and its options. */
constexpr const char* zoomout_usage =
    "  -zoomout           refine the map with ZoomOut on Laplace-Beltrami bases (of the mesh for an\n"
    "                     .off file with faces, else of the point cloud); every point is then matched\n"
    "  -zoomout_k0 N      first basis size (default 20)\n"
    "  -zoomout_k1 N      last basis size, less than each shape's point count (default 100)\n"
    "  -zoomout_step N    basis size step (default 5)\n"
    "  -zoomout_both_ways refine the map and its inverse together, each kept the other's inverse\n"
    "                     (bijective ZoomOut; about 4 times the searches)\n";

/** \brief The usage lines of -zoomout_partial, for the programs that match two shapes. */
constexpr const char* zoomout_partial_usage =
    "  -zoomout_partial   one shape is a part of the other (a scan that lacks a side or a limb),\n"
    "                     both on one scale: ZoomOut fits rectangular maps, sized by the\n"
    "                     shapes' Laplacian eigenvalues\n";

/** \brief options followed by the options of ZoomOut, for parseArguments (-zoomout itself is a
 * switch).
 */
std::vector<std::string>
withZoomOutOptions (std::vector<std::string> options);

/** \brief Reads -zoomout and its options into options (threads from -threads; -zoomout_partial
 * and -zoomout_both_ways, switches the program must accept, into ZoomOutOptions::partial and
 * both_ways); false with a one-line error for a value that is not a whole number, a schedule
 * that is not 1 <= k0 <= k1 with step >= 1, options without -zoomout, or both switches.
 */
bool
readZoomOut (int argc, char** argv, int threads, bool& enabled, ZoomOutOptions& options);

/** \brief The count first eigenpairs of a loaded shape's Laplacian (computeFileBasis: its
 * mesh's when path is an OFF file with faces, else the point cloud's). Prints which and the
 * time; false with a one-line error.
 */
bool
computeZoomOutBasis (const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& vertices, int count,
                     LaplacianBasis& basis);

/** \brief Refines map with zoomOut and prints the time; false with a one-line error. */
bool
refineWithZoomOut (const LaplacianBasis& source, const LaplacianBasis& target, const ZoomOutOptions& options,
                   std::vector<int>& map);

}  // namespace program
}  // namespace symmatch
}  // namespace pcl
