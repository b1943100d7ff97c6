// Finds a shape's left/right self-map with the learned embedding.
#include <pcl/symmatch/command_line.h>
#include <pcl/symmatch/default_model.h>
#include <pcl/symmatch/map_error.h>
#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/shape_io.h>
#include <pcl/symmatch/symmetry_estimation.h>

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
  print_info ("Usage: %s [options] <shape>\n"
              "Finds the symmetric point of every point of a shape (a point cloud or a mesh: .pcd .ply .obj\n"
              ".off; for a mesh its vertices) with the learned embedding.\n"
              "  -model FILE        model file (default: %s)\n"
              "  -map FILE          one line per point: the 0-based index of its symmetric point (-1: none)\n"
              "  -colored FILE.ply  the shape with symmetric points in one colour\n"
              "  -truth FILE        the true self-map (same format as -map): report the mean error\n"
              "  -axis x|y|z        the axis the shape is reflected along (default x)\n"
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
  if (!checkCommandLine (argc, argv, {"-model", "-map", "-colored", "-truth", "-axis", "-threads"}, {}, files, error)) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  if (files.size () != 1) {
    print_error ("expected one shape, got %zu file arguments (-h for help)\n", files.size ());
    return 1;
  }
  std::string model_path = getDefaultModelPath (), map_path, colored_path, truth_path, axis_name = "x";
  int threads = 0;
  parse_argument (argc, argv, "-model", model_path);
  parse_argument (argc, argv, "-map", map_path);
  parse_argument (argc, argv, "-truth", truth_path);
  parse_argument (argc, argv, "-colored", colored_path);
  parse_argument (argc, argv, "-axis", axis_name);
  parse_argument (argc, argv, "-threads", threads);
  const std::string axes = "xyz";
  if (axis_name.size () != 1 || axes.find (axis_name[0]) == std::string::npos) {
    print_error ("-axis must be x, y or z, not '%s'\n", axis_name.c_str ());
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
  const auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  if (!loadShape (files[0], *cloud, error)) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  print_info ("shape %s: %zu points; %.0f ms\n", files[0].c_str (), cloud->size (), timer.toc ());

  timer.tic ();
  SymmetryEstimation<pcl::PointXYZ> symmetry;
  symmetry.setModel (model);
  symmetry.setAxis (int (axes.find (axis_name[0])));
  symmetry.setNumberOfThreads (unsigned (threads));
  symmetry.setInputCloud (cloud);
  pcl::Correspondences correspondences;
  std::vector<int> self_map;
  if (!symmetry.compute (correspondences, self_map)) {
    return 1;  // the estimator has said why
  }
  print_info ("embedding and matching: %.0f ms\n", timer.toc ());

  if (!truth_path.empty ()) {
    std::vector<int> truth;
    double mean_error;
    if (!loadIndexMap (truth_path, truth, error)) {
      print_error ("%s\n", error.c_str ());
      return 1;
    }
    if (!euclideanMapError (*cloud, self_map, truth, mean_error, error)) {
      print_error ("%s: %s\n", truth_path.c_str (), error.c_str ());
      return 1;
    }
    pcl::PointXYZ low, high;
    pcl::getMinMax3D (*cloud, low, high);
    const double diagonal = (high.getVector3fMap () - low.getVector3fMap ()).norm ();
    print_info ("mean distance to the true mirror point: %g (%.2f%% of the bounding-box diagonal)\n", mean_error,
                100.0 * mean_error / diagonal);
  }
  if (!map_path.empty ()) {
    if (!saveIndexMap (map_path, self_map, error)) {
      print_error ("%s\n", error.c_str ());
      return 1;
    }
    print_info ("wrote the self-map to %s\n", map_path.c_str ());
  }
  if (!colored_path.empty ()) {
    pcl::PointCloud<pcl::PointXYZRGB> picture;
    symmetryColors (*cloud, self_map, picture);
    if (!saveColoredPly (colored_path, picture, error)) {
      print_error ("%s\n", error.c_str ());
      return 1;
    }
    print_info ("wrote the coloured shape to %s\n", colored_path.c_str ());
  }
  return 0;
}
