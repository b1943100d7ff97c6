#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <vector>

namespace pcl {
namespace symmatch {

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
