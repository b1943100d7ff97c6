#include "support/zoomout_refinement.h"

#include "support/options.h"

#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>

#include <limits>
#include <utility>

namespace pcl {
namespace symmatch {
namespace program {

std::vector<std::string>
withZoomOutOptions (std::vector<std::string> options)
{
  options.insert (options.end (), {"-zoomout_k0", "-zoomout_k1", "-zoomout_step"});
  return options;
}

bool
readZoomOut (int argc, char** argv, int threads, bool& enabled, ZoomOutOptions& options)
{
  enabled = pcl::console::find_switch (argc, argv, "-zoomout");
  options = ZoomOutOptions ();
  options.threads = threads;
  const std::pair<const char*, int*> values[] = {
      {"-zoomout_k0", &options.k_start}, {"-zoomout_k1", &options.k_end}, {"-zoomout_step", &options.step}};
  for (const auto& [name, value] : values) {
    const int index = pcl::console::find_argument (argc, argv, name);
    if (index < 0)
      continue;
    if (!enabled) {
      pcl::console::print_error ("%s needs -zoomout\n", name);
      return false;
    }
    if (!readOption (argc, argv, name, std::numeric_limits<int>::min (), *value))
      return false;
  }
  options.partial = pcl::console::find_switch (argc, argv, "-zoomout_partial");
  options.both_ways = pcl::console::find_switch (argc, argv, "-zoomout_both_ways");
  for (const auto& [name, given] :
       {std::make_pair ("-zoomout_partial", options.partial), std::make_pair ("-zoomout_both_ways", options.both_ways)})
    if (given && !enabled) {
      pcl::console::print_error ("%s needs -zoomout\n", name);
      return false;
    }
  if (options.partial && options.both_ways) {
    pcl::console::print_error ("-zoomout_both_ways fits square maps: not with -zoomout_partial\n");
    return false;
  }
  if (options.k_start < 1 || options.step < 1) {
    pcl::console::print_error ("-zoomout_k0 and -zoomout_step must be at least 1 (got %d and %d)\n", options.k_start,
                               options.step);
    return false;
  }
  if (options.k_end < options.k_start) {
    pcl::console::print_error ("-zoomout_k1 (%d) must be at least -zoomout_k0 (%d)\n", options.k_end, options.k_start);
    return false;
  }
  return true;
}

bool
computeZoomOutBasis (const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& vertices, int count,
                     LaplacianBasis& basis)
{
  pcl::console::TicToc timer;
  timer.tic ();
  bool used_mesh;
  std::string error;
  if (!computeFileBasis (path, vertices, count, basis, used_mesh, error)) {
    pcl::console::print_error ("%s\n", error.c_str ());
    return false;
  }
  pcl::console::print_info ("basis of %s: %d eigenpairs of the %s Laplacian, %.0f ms\n", path.c_str (), count,
                            used_mesh ? "mesh" : "point-cloud", timer.toc ());
  return true;
}

bool
refineWithZoomOut (const LaplacianBasis& source, const LaplacianBasis& target, const ZoomOutOptions& options,
                   std::vector<int>& map)
{
  pcl::console::TicToc timer;
  timer.tic ();
  std::string error;
  if (!zoomOut (source, target, options, map, error)) {
    pcl::console::print_error ("ZoomOut: %s\n", error.c_str ());
    return false;
  }
  pcl::console::print_info ("ZoomOut %d -> %d, step %d%s: %.0f ms\n", options.k_start, options.k_end, options.step,
                            options.partial ? ", rectangular maps" : (options.both_ways ? ", both ways" : ""),
                            timer.toc ());
  return true;
}

}  // namespace program
}  // namespace symmatch
}  // namespace pcl
