#pragma once
// What the matching programs share: argument checking, the model, and the outputs.

#include "common/atomic_file.h"
#include "common/file_extension.h"
#include "support/command_line.h"
#include <pcl/symmatch/data/dataset.h>
#include <pcl/symmatch/default_model.h>
#include <pcl/symmatch/evaluation/map_error.h>
#include <pcl/symmatch/geometry/laplace_beltrami.h>
#include <pcl/symmatch/matching/zoomout.h>
#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/point_types.h>
#include <pcl/symmatch/shape_io.h>

#include <pcl/common/common.h>
#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <climits>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <unistd.h>

namespace pcl {
namespace symmatch {
namespace program {

/** \brief Handles -h and checks the command line; returns -1 to go on, else the exit code. */
inline int
parseArguments (int argc, char** argv, const std::vector<std::string>& options,
                const std::vector<std::string>& switches, std::size_t file_count, const char* files_wanted,
                void (*usage) (const char*), std::vector<std::string>& files)
{
  if (pcl::console::find_switch (argc, argv, "-h") || pcl::console::find_switch (argc, argv, "--help")) {
    usage (argv[0]);
    return 0;
  }
  std::string error;
  if (!checkCommandLine (argc, argv, options, switches, files, error)) {
    pcl::console::print_error ("%s\n", error.c_str ());
    return 1;
  }
  if (files.size () != file_count) {
    pcl::console::print_error ("expected %s, got %zu file arguments (-h for help)\n", files_wanted, files.size ());
    return 1;
  }
  return -1;
}

/** \brief Reads the number of option name into value when it is given (readIntegerOption or
 * readNumberOption, by the type of value), at least minimum; false with a one-line error.
 */
template <typename Number>
inline bool
readOption (int argc, char** argv, const char* name, Number minimum, Number& value)
{
  std::string error;
  bool read;
  if constexpr (std::is_integral_v<Number>) {
    const long long maximum = std::numeric_limits<Number>::max () > std::numeric_limits<long long>::max ()
                                  ? std::numeric_limits<long long>::max ()
                                  : (long long)std::numeric_limits<Number>::max ();
    long long number = (long long)value;
    read = readIntegerOption (argc, argv, name, (long long)minimum, maximum, number, error);
    value = Number (number);
  }
  else {
    double number = double (value);
    read = readNumberOption (argc, argv, name, double (minimum), double (std::numeric_limits<Number>::max ()), number,
                             error);
    value = Number (number);
  }
  if (!read)
    pcl::console::print_error ("%s\n", error.c_str ());
  return read;
}

/** \brief Reads -threads (0, the default: all cores); false with a one-line error. */
inline bool
readThreads (int argc, char** argv, int& threads)
{
  threads = 0;
  return readOption (argc, argv, "-threads", 0, threads);
}

/** \brief The usage lines of -zoomout and its options. */
constexpr const char* zoomout_usage =
    "  -zoomout           refine the map with ZoomOut on Laplace-Beltrami bases (of the mesh for an\n"
    "                     .off file with faces, else of the point cloud); every point is then matched\n"
    "  -zoomout_k0 N      first basis size (default 20)\n"
    "  -zoomout_k1 N      last basis size, less than each shape's point count (default 100)\n"
    "  -zoomout_step N    basis size step (default 5)\n";

/** \brief options followed by the options of ZoomOut, for parseArguments (-zoomout itself is a
 * switch).
 */
inline std::vector<std::string>
withZoomOutOptions (std::vector<std::string> options)
{
  options.insert (options.end (), {"-zoomout_k0", "-zoomout_k1", "-zoomout_step"});
  return options;
}

/** \brief Reads -zoomout and its options into options (threads from -threads); false with a
 * one-line error for a value that is not a whole number, a schedule that is not
 * 1 <= k0 <= k1 with step >= 1, or options without -zoomout.
 */
inline bool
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

/** \brief The count first eigenpairs of a loaded shape's Laplacian: its mesh's when path is an
 * OFF file with faces, else the point cloud's. Prints which and the time; false with a
 * one-line error.
 */
inline bool
computeZoomOutBasis (const std::string& path, const pcl::PointCloud<pcl::PointXYZ>& vertices, int count,
                     LaplacianBasis& basis)
{
  pcl::console::TicToc timer;
  timer.tic ();
  const std::string extension = lowercaseExtension (path);
  std::vector<Eigen::Vector3i> triangles;
  std::string error;
  if (extension == ".off") {
    pcl::PointCloud<pcl::PointXYZ> mesh_vertices;
    // Without (usable) faces an OFF file is a point cloud, as loadShape reads it.
    if (!loadMesh (path, mesh_vertices, triangles, error))
      triangles.clear ();
  }
  if (!computeShapeBasis (vertices, triangles, count, basis, error)) {
    pcl::console::print_error ("%s: %s\n", path.c_str (), error.c_str ());
    return false;
  }
  pcl::console::print_info ("basis of %s: %d eigenpairs of the %s Laplacian, %.0f ms\n", path.c_str (), count,
                            triangles.empty () ? "point-cloud" : "mesh", timer.toc ());
  return true;
}

/** \brief Refines map with zoomOut and prints the time; false with a one-line error. */
inline bool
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
  pcl::console::print_info ("ZoomOut %d -> %d, step %d: %.0f ms\n", options.k_start, options.k_end, options.step,
                            timer.toc ());
  return true;
}

/** \brief Reads where the data is: -folder DIR (your own data, doc/evaluation.md), or
 * -dataset NAME (default faust_r) under -data DIR (default: the environment variable
 * SYMMATCH_DATA). A name in aliases is read as the dataset it maps to (faust_n: faust_r,
 * which the caller then makes noisy); name gets the name as given. False with a one-line
 * error.
 */
inline bool
readDataset (int argc, char** argv, const std::vector<std::pair<std::string, std::string>>& aliases, std::string& name,
             DatasetDescription& dataset)
{
  std::string root, folder, error;
  name = "faust_r";
  if (const char* environment = std::getenv ("SYMMATCH_DATA"))
    root = environment;
  pcl::console::parse_argument (argc, argv, "-data", root);
  pcl::console::parse_argument (argc, argv, "-dataset", name);
  pcl::console::parse_argument (argc, argv, "-folder", folder);
  if (!folder.empty ()) {
    if (pcl::console::find_argument (argc, argv, "-dataset") >= 0) {
      pcl::console::print_error ("give either -folder or -dataset, not both\n");
      return false;
    }
    if (!describeDatasetFolder (folder, dataset, error)) {
      pcl::console::print_error ("%s\n", error.c_str ());
      return false;
    }
    name = dataset.name;
    return true;
  }
  if (root.empty ()) {
    pcl::console::print_error (
        "no data: give -data DIR (the folder holding faust_r/, faust_a/, scape_a/) or set SYMMATCH_DATA\n");
    return false;
  }
  std::string read_as = name;
  for (const auto& [alias, target] : aliases)
    if (name == alias)
      read_as = target;
  if (!describeDataset (root, read_as, dataset, error)) {
    for (const auto& alias : aliases)
      if (error.rfind ("unknown dataset", 0) == 0)
        error += ", or " + alias.first;
    pcl::console::print_error ("%s\n", error.c_str ());
    return false;
  }
  return true;
}

/** \brief False with a one-line error when path's folder does not exist, so that a typo is
 * found before the work rather than after it.
 */
inline bool
checkOutputFolder (const std::string& path)
{
  const std::filesystem::path folder = std::filesystem::path (path).parent_path ();
  std::error_code code;
  if (path.empty () || folder.empty () || std::filesystem::is_directory (folder, code))
    return true;
  pcl::console::print_error ("cannot write %s: no folder %s\n", path.c_str (), folder.c_str ());
  return false;
}

/** \brief Writes text to path atomically; false with a one-line error. */
inline bool
writeTextFile (const std::string& path, const std::string& text)
{
  std::string error;
  if (replaceFile (
          path, [&] (int fd, const std::string& temp, std::string& e) { return writeAll (fd, text, temp, e); }, error))
    return true;
  pcl::console::print_error ("%s\n", error.c_str ());
  return false;
}

/** \brief Reads a shape to embed (loadShape); refuses one whose points all coincide, as a
 * single point does, since it has no extent to normalise. False with a one-line error.
 */
inline bool
loadInputShape (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  std::string error;
  if (!loadShape (path, cloud, error)) {
    pcl::console::print_error ("%s\n", error.c_str ());
    return false;
  }
  const Eigen::Vector3f first = cloud[0].getVector3fMap ();
  for (const pcl::PointXYZ& point : cloud)
    if (point.getVector3fMap () != first)
      return true;
  pcl::console::print_error ("'%s': its %zu point(s) all coincide, and a shape needs extent to be embedded\n",
                             path.c_str (), cloud.size ());
  return false;
}

/** \brief This machine's physical memory in GB (GiB). */
inline double
physicalMemoryGb ()
{
  return double (::sysconf (_SC_PHYS_PAGES)) * double (::sysconf (_SC_PAGE_SIZE)) / (1024.0 * 1024.0 * 1024.0);
}

/** \brief A default model's path (getDefaultModelPath () or getDefaultSymmetryModelPath ())
 * for a usage text.
 */
inline std::string
defaultModelText (const std::string& path)
{
  return path.empty () ? "none installed" : path;
}

/** \brief Loads a model that makes the programs' 20-dimensional descriptors; null on error. */
inline EmbeddingModel::Ptr
loadDescriptorModel (const std::string& path)
{
  if (path.empty ()) {
    pcl::console::print_error ("no model given and none installed: use -model FILE\n");
    return nullptr;
  }
  pcl::console::TicToc timer;
  timer.tic ();
  std::string error;
  EmbeddingModel::Ptr model = loadModel (path, error);
  if (!model) {
    pcl::console::print_error ("%s\n", error.c_str ());
    return nullptr;
  }
  if (model->getEmbeddingSize () != pcl::SymmatchSignature20::descriptorSize ()) {
    pcl::console::print_error ("%s: this program uses %d-dimensional descriptors, the model makes %d\n", path.c_str (),
                               pcl::SymmatchSignature20::descriptorSize (), model->getEmbeddingSize ());
    return nullptr;
  }
  pcl::console::print_info ("model %s: %.0f ms\n", path.c_str (), timer.toc ());
  return model;
}

/** \brief With a truth file, prints the mean Euclidean error of map on target. */
inline bool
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
  return true;
}

/** \brief Writes the map and the picture where asked (empty path: not asked). */
inline bool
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
