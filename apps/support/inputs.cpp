#include "support/inputs.h"

#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/point_types.h>
#include <pcl/symmatch/shape_io.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>

#include <cstdlib>

namespace pcl {
namespace symmatch {
namespace program {

bool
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

std::string
defaultModelText (const std::string& path)
{
  return path.empty () ? "none installed" : path;
}

EmbeddingModel::Ptr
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

bool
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

}  // namespace program
}  // namespace symmatch
}  // namespace pcl
