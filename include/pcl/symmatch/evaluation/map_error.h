#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstddef>
#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief Mean Euclidean distance, on the target, between where a map sends each point and
 * where the ground truth sends it, over the points the map matches and the truth gives a
 * partner (entries >= 0; -1 is no match, in either). A quick measure for shapes in one frame;
 * geodesic errors are the measure of record. Returns false with a one-line reason when the
 * maps and the target disagree in size or range, when the truth gives no point a partner or
 * when the map matches none of those that have one.
 */
bool
euclideanMapError (const pcl::PointCloud<pcl::PointXYZ>& target, const std::vector<int>& map,
                   const std::vector<int>& truth, double& mean_error, std::string& error);

/** \brief How a map's answers stand against the truth of which points have a partner
 * (truth >= 0) and which have none (-1, a part the target lacks).
 * \ingroup symmatch
 */
struct MatchAnswers
{
  std::size_t matched_with_partner = 0, unmatched_with_partner = 0;
  std::size_t matched_without_partner = 0, unmatched_without_partner = 0;

  /** \brief Of the matches kept, the fraction whose point has a partner (1 for none kept). */
  double
  precision () const
  {
    const std::size_t kept = matched_with_partner + matched_without_partner;
    return kept ? double (matched_with_partner) / double (kept) : 1.0;
  }
  /** \brief Of the points that have a partner, the fraction matched (1 for none). */
  double
  recall () const
  {
    const std::size_t partnered = matched_with_partner + unmatched_with_partner;
    return partnered ? double (matched_with_partner) / double (partnered) : 1.0;
  }
};

/** \brief Counts map's answers (-1 or a match) against truth's (-1 or a partner), over the
 * entries both have.
 */
MatchAnswers
countMatchAnswers (const std::vector<int>& map, const std::vector<int>& truth);

}  // namespace symmatch
}  // namespace pcl
