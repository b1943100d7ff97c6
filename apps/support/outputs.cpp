#include "support/outputs.h"

#include "common/atomic_file.h"
#include <pcl/symmatch/evaluation/map_error.h>
#include <pcl/symmatch/shape_io.h>

#include <pcl/common/common.h>
#include <pcl/console/print.h>

#include <filesystem>
#include <system_error>

namespace pcl {
namespace symmatch {
namespace program {

bool
checkOutputFolder (const std::string& path)
{
  const std::filesystem::path folder = std::filesystem::path (path).parent_path ();
  std::error_code code;
  if (path.empty () || folder.empty () || std::filesystem::is_directory (folder, code))
    return true;
  pcl::console::print_error ("cannot write %s: no folder %s\n", path.c_str (), folder.c_str ());
  return false;
}

bool
writeTextFile (const std::string& path, const std::string& text)
{
  std::string error;
  if (replaceFileContents (path, text, error))
    return true;
  pcl::console::print_error ("%s\n", error.c_str ());
  return false;
}

bool
reportError (const std::string& truth_path, const pcl::PointCloud<pcl::PointXYZ>& target, const std::vector<int>& map,
             const char* what)
{
  if (truth_path.empty ())
    return true;
  std::vector<int> truth;
  std::string error;
  double mean_error;
  if (!loadIndexMap (truth_path, truth, error)) {
    pcl::console::print_error ("%s\n", error.c_str ());
    return false;
  }
  if (!euclideanMapError (target, map, truth, mean_error, error)) {
    pcl::console::print_error ("%s: %s\n", truth_path.c_str (), error.c_str ());
    return false;
  }
  pcl::PointXYZ low, high;
  pcl::getMinMax3D (target, low, high);
  const double diagonal = (high.getVector3fMap () - low.getVector3fMap ()).norm ();
  pcl::console::print_info ("mean distance to the true %s: %g (%.2f%% of the bounding-box diagonal)\n", what,
                            mean_error, 100.0 * mean_error / diagonal);
  // Where either side says "no match" (-1), how the answers stand against the truth's.
  const MatchAnswers answers = countMatchAnswers (map, truth);
  if (answers.unmatched_with_partner + answers.matched_without_partner + answers.unmatched_without_partner > 0)
    pcl::console::print_info ("matches kept: %zu, of which %.1f%% have a true match; %.1f%% of the %zu points "
                              "that have one are matched\n",
                              answers.matched_with_partner + answers.matched_without_partner,
                              100.0 * answers.precision (), 100.0 * answers.recall (),
                              answers.matched_with_partner + answers.unmatched_with_partner);
  return true;
}

bool
writeOutputs (const std::string& map_path, const std::vector<int>& map, const std::string& picture_path,
              const pcl::PointCloud<pcl::PointXYZRGB>& picture)
{
  std::string error;
  if (!map_path.empty ()) {
    if (!saveIndexMap (map_path, map, error)) {
      pcl::console::print_error ("%s\n", error.c_str ());
      return false;
    }
    pcl::console::print_info ("wrote the map to %s\n", map_path.c_str ());
  }
  if (!picture_path.empty ()) {
    if (!saveColoredPly (picture_path, picture, error)) {
      pcl::console::print_error ("%s\n", error.c_str ());
      return false;
    }
    pcl::console::print_info ("wrote the coloured picture to %s\n", picture_path.c_str ());
  }
  return true;
}

}  // namespace program
}  // namespace symmatch
}  // namespace pcl
