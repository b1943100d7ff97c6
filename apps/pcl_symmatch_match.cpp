// Matches two shapes with the learned embedding: each source point gets its nearest target
// point in descriptor space.
#include <pcl/symmatch/command_line.h>
#include <pcl/symmatch/default_model.h>
#include <pcl/symmatch/embedding_correspondence_estimation.h>
#include <pcl/symmatch/map_error.h>
#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/shape_io.h>

#include <pcl/common/common.h>
#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>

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
              "  -max_distance F    largest descriptor distance of a match\n"
              "  -threads N         threads (default: all cores)\n"
              "  -h                 this help\n",
              program, getDefaultModelPath ().empty () ? "none installed" : getDefaultModelPath ().c_str ());
}

}  // namespace

int
main (int argc, char** argv)
{
  if (find_switch (argc, argv, "-h") || find_switch (argc, argv, "--help")) {
    printUsage (argv[0]);
    return 0;
  }
  std::vector<std::string> files;
  std::string error;
  if (!checkCommandLine (argc, argv, {"-model", "-map", "-colored", "-truth", "-max_distance", "-threads"},
                         {"-reciprocal"}, files, error)) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  if (files.size () != 2) {
    print_error ("expected a source and a target shape, got %zu file arguments (-h for help)\n", files.size ());
    return 1;
  }
  std::string model_path = getDefaultModelPath (), map_path, colored_path, truth_path;
  float max_distance = -1;
  int threads = 0;
  parse_argument (argc, argv, "-model", model_path);
  parse_argument (argc, argv, "-map", map_path);
  parse_argument (argc, argv, "-truth", truth_path);
  parse_argument (argc, argv, "-colored", colored_path);
  parse_argument (argc, argv, "-max_distance", max_distance);
  parse_argument (argc, argv, "-threads", threads);
  if (find_argument (argc, argv, "-max_distance") >= 0 && !(max_distance >= 0)) {
    print_error ("-max_distance must be a non-negative number\n");
    return 1;
  }
  if (threads < 0) {
    print_error ("-threads must be 0 (all cores) or more\n");
    return 1;
  }
  if (model_path.empty ()) {
    print_error ("no model given and none installed: use -model FILE\n");
    return 1;
  }

  TicToc timer;
  timer.tic ();
  const EmbeddingModel::Ptr model = loadModel (model_path, error);
  if (!model) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  if (model->getEmbeddingSize () != pcl::SymmatchSignature20::descriptorSize ()) {
    print_error ("%s: this program uses %d-dimensional descriptors, the model makes %d\n", model_path.c_str (),
                 pcl::SymmatchSignature20::descriptorSize (), model->getEmbeddingSize ());
    return 1;
  }
  print_info ("model %s: %.0f ms\n", model_path.c_str (), timer.toc ());

  timer.tic ();
  const auto source = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  const auto target = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  if (!loadShape (files[0], *source, error) || !loadShape (files[1], *target, error)) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  print_info ("source %s: %zu points; target %s: %zu points; %.0f ms\n", files[0].c_str (), source->size (),
              files[1].c_str (), target->size (), timer.toc ());

  timer.tic ();
  EmbeddingCorrespondenceEstimation<pcl::PointXYZ> matcher;
  matcher.setModel (model);
  matcher.setNumberOfThreads (unsigned (threads));
  matcher.setReciprocal (find_switch (argc, argv, "-reciprocal"));
  if (max_distance >= 0)
    matcher.setMaxDescriptorDistance (max_distance);
  matcher.setInputSource (source);
  matcher.setInputTarget (target);
  pcl::Correspondences correspondences;
  if (!matcher.compute (correspondences)) {
    return 1;  // the estimator has said why
  }
  print_info ("embedding and matching: %.0f ms, %zu correspondences\n", timer.toc (), correspondences.size ());

  const std::vector<int> map = toIndexMap (correspondences, source->size ());
  if (!truth_path.empty ()) {
    std::vector<int> truth;
    double mean_error;
    if (!loadIndexMap (truth_path, truth, error)) {
      print_error ("%s\n", error.c_str ());
      return 1;
    }
    if (!euclideanMapError (*target, map, truth, mean_error, error)) {
      print_error ("%s: %s\n", truth_path.c_str (), error.c_str ());
      return 1;
    }
    pcl::PointXYZ low, high;
    pcl::getMinMax3D (*target, low, high);
    const double diagonal = (high.getVector3fMap () - low.getVector3fMap ()).norm ();
    print_info ("mean distance to the true match: %g (%.2f%% of the bounding-box diagonal)\n", mean_error,
                100.0 * mean_error / diagonal);
  }
  if (!map_path.empty ()) {
    if (!saveIndexMap (map_path, map, error)) {
      print_error ("%s\n", error.c_str ());
      return 1;
    }
    print_info ("wrote the map to %s\n", map_path.c_str ());
  }
  if (!colored_path.empty ()) {
    pcl::PointCloud<pcl::PointXYZRGB> picture;
    sideBySide (*source, *target, map, picture);
    if (!saveColoredPly (colored_path, picture, error)) {
      print_error ("%s\n", error.c_str ());
      return 1;
    }
    print_info ("wrote the coloured pair to %s\n", colored_path.c_str ());
  }
  return 0;
}
