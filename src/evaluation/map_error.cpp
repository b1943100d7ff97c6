#include <pcl/symmatch/evaluation/map_error.h>

#include <algorithm>

namespace pcl {
namespace symmatch {

bool
euclideanMapError (const pcl::PointCloud<pcl::PointXYZ>& target, const std::vector<int>& map,
                   const std::vector<int>& truth, double& mean_error, std::string& error)
{
  if (map.size () != truth.size ()) {
    error =
        "the ground truth has " + std::to_string (truth.size ()) + " entries, the map " + std::to_string (map.size ());
    return false;
  }
  const auto valid = [&] (int index) { return index >= -1 && index < int (target.size ()); };
  double total = 0;
  std::size_t counted = 0, with_truth = 0;
  for (std::size_t i = 0; i < map.size (); ++i) {
    if (!valid (truth[i]) || !valid (map[i])) {
      error = "entry " + std::to_string (i) + " names no point of the target";
      return false;
    }
    with_truth += truth[i] >= 0;
    if (map[i] < 0 || truth[i] < 0)
      continue;
    total += (target[map[i]].getVector3fMap () - target[truth[i]].getVector3fMap ()).norm ();
    ++counted;
  }
  if (with_truth == 0) {
    error = "the ground truth gives no point a match";
    return false;
  }
  if (counted == 0) {
    error = "the map matches no point that has a true match";
    return false;
  }
  mean_error = total / double (counted);
  return true;
}

MatchAnswers
countMatchAnswers (const std::vector<int>& map, const std::vector<int>& truth)
{
  MatchAnswers answers;
  for (std::size_t i = 0; i < std::min (map.size (), truth.size ()); ++i) {
    if (truth[i] >= 0)
      ++(map[i] >= 0 ? answers.matched_with_partner : answers.unmatched_with_partner);
    else
      ++(map[i] >= 0 ? answers.matched_without_partner : answers.unmatched_without_partner);
  }
  return answers;
}

}  // namespace symmatch
}  // namespace pcl
