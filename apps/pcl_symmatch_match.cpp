// Matches two shapes with the learned embedding: each source point gets its nearest target
// point in descriptor space.
#include "support/inputs.h"
#include "support/options.h"
#include "support/outputs.h"
#include "support/zoomout_refinement.h"

#include <pcl/symmatch/default_model.h>
#include <pcl/symmatch/embedding_correspondence_estimation.h>
#include <pcl/symmatch/shape_io.h>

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
  print_info ("Usage: %s [options] <source> <target>\n"
              "Matches two shapes (point clouds or meshes: .pcd .ply .obj .off; for a mesh its vertices)\n"
              "with the learned embedding.\n"
              "  -model FILE        model file (default: %s)\n"
              "  -map FILE          one line per source point: the 0-based index of its matched target\n"
              "                     point (-1 where there is none)\n"
              "  -colored FILE.ply  source and target side by side, corresponding points in one colour\n"
              "  -truth FILE        the true map (same format as -map): report the mean error\n"
              "  -reciprocal        keep only mutual nearest neighbours\n"
              "%s"
              "  -aligned           the shapes already stand as the model's training shapes did: keep\n"
              "                     their own axes (a model trained with -frame principal otherwise\n"
              "                     finds each shape's frame itself)\n"
              "%s"
              "%s"
              "%s"
              "%s"
              "  -threads N         threads (default: all cores)\n"
              "  -h                 this help\n",
              program, program::defaultModelText (getDefaultModelPath ()).c_str (), program::max_distance_usage,
              program::frame_choice_usage, program::averaging_usage, program::zoomout_usage,
              program::zoomout_partial_usage);
}

}  // namespace

int
main (int argc, char** argv)
{
  std::vector<std::string> files;
  const int status = program::parseArguments (
      argc, argv,
      program::withZoomOutOptions (
          {"-model", "-map", "-colored", "-truth", "-max_distance", "-average", "-average_points", "-threads"}),
      {"-reciprocal", "-aligned", "-vote", "-zoomout", "-zoomout_both_ways", "-zoomout_partial", "-no_match"}, 2,
      "a source and a target shape", printUsage, files);
  if (status >= 0)
    return status;
  std::string model_path = getDefaultModelPath (), map_path, colored_path, truth_path;
  float max_distance = -1;
  parse_argument (argc, argv, "-model", model_path);
  parse_argument (argc, argv, "-map", map_path);
  parse_argument (argc, argv, "-colored", colored_path);
  parse_argument (argc, argv, "-truth", truth_path);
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
  const auto source = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  const auto target = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  if (!program::loadInputShape (files[0], *source) || !program::loadInputShape (files[1], *target))
    return 1;
  print_info ("source %s: %zu points; target %s: %zu points; %.0f ms\n", files[0].c_str (), source->size (),
              files[1].c_str (), target->size (), timer.toc ());

  timer.tic ();
  EmbeddingCorrespondenceEstimation<pcl::PointXYZ> matcher;
  matcher.setModel (model);
  matcher.setNumberOfThreads (unsigned (threads));
  matcher.setReciprocal (find_switch (argc, argv, "-reciprocal"));
  matcher.setFrameChoice (frame_choice);
  matcher.setSubsetAveraging (averaging);
  if (max_distance >= 0)
    matcher.setMaxDescriptorDistance (max_distance);
  matcher.setInputSource (source);
  matcher.setInputTarget (target);
  pcl::Correspondences correspondences;
  if (!matcher.compute (correspondences))
    return 1;  // the estimator has said why
  print_info ("embedding and matching: %.0f ms, %zu correspondences\n", timer.toc (), correspondences.size ());

  std::vector<int> map = toIndexMap (correspondences, source->size ());
  if (zoomout) {
    LaplacianBasis source_basis, target_basis;
    if (!program::computeZoomOutBasis (files[0], *source, zoomout_options.k_end, source_basis) ||
        !program::computeZoomOutBasis (files[1], *target, zoomout_options.k_end, target_basis) ||
        !program::refineWithZoomOut (source_basis, target_basis, zoomout_options, map))
      return 1;
  }
  pcl::PointCloud<pcl::PointXYZRGB> picture;
  if (!colored_path.empty ())
    sideBySide (*source, *target, map, picture);
  return program::reportError (truth_path, *target, map, "match") &&
                 program::writeOutputs (map_path, map, colored_path, picture)
             ? 0
             : 1;
}
