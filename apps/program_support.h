#pragma once
// What the matching programs share: argument checking, the model, and the outputs.

#include <pcl/symmatch/command_line.h>
#include <pcl/symmatch/default_model.h>
#include <pcl/symmatch/map_error.h>
#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/point_types.h>
#include <pcl/symmatch/shape_io.h>

#include <pcl/common/common.h>
#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>

#include <string>
#include <vector>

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

/** \brief Reads -threads (0: all cores); false with a one-line error for a negative value. */
inline bool
readThreads (int argc, char** argv, int& threads)
{
  threads = 0;
  pcl::console::parse_argument (argc, argv, "-threads", threads);
  if (threads < 0) {
    pcl::console::print_error ("-threads must be 0 (all cores) or more\n");
    return false;
  }
  return true;
}

/** \brief The default model's path for a usage text. */
inline std::string
defaultModelText ()
{
  const std::string path = getDefaultModelPath ();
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
