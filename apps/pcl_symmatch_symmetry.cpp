// Finds a shape's left/right self-map with the learned embedding.
#include "support/inputs.h"
#include "support/options.h"
#include "support/outputs.h"
#include "support/zoomout_refinement.h"

#include <pcl/symmatch/default_model.h>
#include <pcl/symmatch/shape_io.h>
#include <pcl/symmatch/symmetry_estimation.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>

#include <string>
#include <vector>

using namespace pcl::console;
using namespace pcl::symmatch;

namespace {

void
printUsage (const char* program)
{
  print_info ("Usage: %s [options] <shape>\n"
              "Finds the symmetric point of every point of a shape (a point cloud or a mesh: .pcd .ply .obj\n"
              ".off; for a mesh its vertices) with the learned embedding.\n"
              "  -model FILE        model file (default: %s)\n"
              "  -map FILE          one line per point: the 0-based index of its symmetric point (-1: none)\n"
              "  -colored FILE.ply  the shape with symmetric points in one colour\n"
              "  -truth FILE        the true self-map (same format as -map): report the mean error\n"
              "%s"
              "  -axis x|y|z        the axis the shape is reflected along (default x; any serves a model\n"
              "                     trained with -frame principal)\n"
              "  -aligned           the shape already stands as the model's training shapes did: keep\n"
              "                     its own axes\n"
              "%s"
              "%s"
              "%s"
              "  -threads N         threads (default: all cores)\n"
              "  -h                 this help\n",
              program, program::defaultModelText (getDefaultSymmetryModelPath ()).c_str (), program::max_distance_usage,
              program::frame_choice_usage, program::averaging_usage, program::zoomout_usage);
}

}  // namespace

int
main (int argc, char** argv)
{
  std::vector<std::string> files;
  const int status = program::parseArguments (
      argc, argv,
      program::withZoomOutOptions ({"-model", "-map", "-colored", "-truth", "-axis", "-max_distance", "-average",
                                    "-average_points", "-threads"}),
      {"-aligned", "-vote", "-zoomout", "-zoomout_both_ways", "-no_match"}, 1, "one shape", printUsage, files);
  if (status >= 0)
    return status;
  std::string model_path = getDefaultSymmetryModelPath (), map_path, colored_path, truth_path, axis_name = "x";
  parse_argument (argc, argv, "-model", model_path);
  parse_argument (argc, argv, "-map", map_path);
  parse_argument (argc, argv, "-colored", colored_path);
  parse_argument (argc, argv, "-truth", truth_path);
  parse_argument (argc, argv, "-axis", axis_name);
  const std::string axes = "xyz";
  if (axis_name.size () != 1 || axes.find (axis_name[0]) == std::string::npos) {
    print_error ("-axis must be x, y or z, not '%s'\n", axis_name.c_str ());
    return 1;
  }
  float max_distance = -1;
  FrameChoice frame_choice;
  SubsetAveraging averaging;
  if (!program::readMaxDistance (argc, argv, max_distance) || !program::readFrameChoice (argc, argv, frame_choice) ||
      !program::readSubsetAveraging (argc, argv, averaging))
    return 1;
  int threads;
  bool zoomout;
  ZoomOutOptions zoomout_options;
  if (!program::readThreads (argc, argv, threads) ||
      !program::readZoomOut (argc, argv, threads, zoomout, zoomout_options))
    return 1;
  if (!program::checkOutputFolder (map_path) || !program::checkOutputFolder (colored_path))
    return 1;
  const EmbeddingModel::Ptr model = program::loadDescriptorModel (model_path);
  if (!model)
    return 1;

  TicToc timer;
  timer.tic ();
  const auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  if (!program::loadInputShape (files[0], *cloud))
    return 1;
  print_info ("shape %s: %zu points; %.0f ms\n", files[0].c_str (), cloud->size (), timer.toc ());

  timer.tic ();
  SymmetryEstimation<pcl::PointXYZ> symmetry;
  symmetry.setModel (model);
  symmetry.setAxis (int (axes.find (axis_name[0])));
  symmetry.setNumberOfThreads (unsigned (threads));
  symmetry.setFrameChoice (frame_choice);
  symmetry.setSubsetAveraging (averaging);
  if (max_distance >= 0)
    symmetry.setMaxDescriptorDistance (max_distance);
  symmetry.setInputCloud (cloud);
  pcl::Correspondences correspondences;
  std::vector<int> self_map;
  if (!symmetry.compute (correspondences, self_map))
    return 1;  // the estimator has said why
  print_info ("embedding and matching: %.0f ms\n", timer.toc ());
  const Eigen::Vector4f& plane = symmetry.getSymmetryPlane ();
  print_info ("symmetry plane: normal (%.4f, %.4f, %.4f), %.4f from the origin\n", plane[0], plane[1], plane[2],
              -plane[3]);
  if (zoomout) {
    // The same refinement as for two shapes, from the symmetry map, with one basis for both.
    LaplacianBasis basis;
    if (!program::computeZoomOutBasis (files[0], *cloud, zoomout_options.k_end, basis) ||
        !program::refineWithZoomOut (basis, basis, zoomout_options, self_map))
      return 1;
  }

  pcl::PointCloud<pcl::PointXYZRGB> picture;
  if (!colored_path.empty ())
    symmetryColors (*cloud, self_map, picture);
  return program::reportError (truth_path, *cloud, self_map, "mirror point") &&
                 program::writeOutputs (map_path, self_map, colored_path, picture)
             ? 0
             : 1;
}
