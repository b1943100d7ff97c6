#include <pcl/symmatch/evaluation/map_error.h>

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
  const auto in_target = [&] (int index) { return index >= 0 && std::size_t (index) < target.size (); };
  double total = 0;
  std::size_t counted = 0;
  for (std::size_t i = 0; i < map.size (); ++i) {
    if (!in_target (truth[i]) || map[i] >= int (target.size ())) {
      error = "entry " + std::to_string (i) + " names no point of the target";
      return false;
    }
    if (map[i] < 0)
      continue;
    total += (target[map[i]].getVector3fMap () - target[truth[i]].getVector3fMap ()).norm ();
    ++counted;
  }
  if (counted == 0) {
    error = "the map matches no point";
    return false;
  }
  mean_error = total / double (counted);
  return true;
}

}  // namespace symmatch
}  // namespace pcl
