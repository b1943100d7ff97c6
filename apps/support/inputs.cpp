#include "support/inputs.h"

#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/point_types.h>
#include <pcl/symmatch/shape_io.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>
#include <pcl/console/time.h>

#include <algorithm>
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

namespace {

/** \brief The comma-separated items of list; false (an error printed) for an empty one or one
 * given twice.
 */
bool
splitList (const std::string& list, const char* flag, std::vector<std::string>& items)
{
  items.clear ();
  std::size_t begin = 0;
  while (true) {
    const std::size_t comma = list.find (',', begin);
    const std::string item = list.substr (begin, comma == std::string::npos ? std::string::npos : comma - begin);
    if (item.empty ()) {
      pcl::console::print_error ("%s '%s' has an empty entry\n", flag, list.c_str ());
      return false;
    }
    if (std::find (items.begin (), items.end (), item) != items.end ()) {
      pcl::console::print_error ("%s '%s' names %s twice\n", flag, list.c_str (), item.c_str ());
      return false;
    }
    items.push_back (item);
    if (comma == std::string::npos)
      return true;
    begin = comma + 1;
  }
}

}  // namespace

bool
readDatasets (int argc, char** argv, const std::vector<std::pair<std::string, std::string>>& aliases,
              std::vector<std::string>& names, std::vector<DatasetDescription>& datasets)
{
  std::string root, folders, list = "faust_r", error;
  if (const char* environment = std::getenv ("SYMMATCH_DATA"))
    root = environment;
  pcl::console::parse_argument (argc, argv, "-data", root);
  pcl::console::parse_argument (argc, argv, "-dataset", list);
  pcl::console::parse_argument (argc, argv, "-folder", folders);
  names.clear ();
  datasets.clear ();
  std::vector<std::string> items;
  if (!folders.empty ()) {
    if (pcl::console::find_argument (argc, argv, "-dataset") >= 0) {
      pcl::console::print_error ("give either -folder or -dataset, not both\n");
      return false;
    }
    if (!splitList (folders, "-folder", items))
      return false;
    for (const std::string& folder : items) {
      DatasetDescription dataset;
      if (!describeDatasetFolder (folder, dataset, error)) {
        pcl::console::print_error ("%s\n", error.c_str ());
        return false;
      }
      names.push_back (dataset.name);
      datasets.push_back (std::move (dataset));
    }
    return true;
  }
  if (!splitList (list, "-dataset", items))
    return false;
  if (root.empty ()) {
    pcl::console::print_error (
        "no data: give -data DIR (the folder holding faust_r/, faust_a/, scape_a/) or set SYMMATCH_DATA\n");
    return false;
  }
  for (const std::string& name : items) {
    std::string read_as = name;
    for (const auto& [alias, target] : aliases)
      if (name == alias)
        read_as = target;
    DatasetDescription dataset;
    if (!describeDataset (root, read_as, dataset, error)) {
      for (const auto& alias : aliases)
        if (error.rfind ("unknown dataset", 0) == 0)
          error += ", or " + alias.first;
      pcl::console::print_error ("%s\n", error.c_str ());
      return false;
    }
    names.push_back (name);
    datasets.push_back (std::move (dataset));
  }
  return true;
}

bool
readDataset (int argc, char** argv, const std::vector<std::pair<std::string, std::string>>& aliases, std::string& name,
             DatasetDescription& dataset)
{
  std::vector<std::string> names;
  std::vector<DatasetDescription> datasets;
  if (!readDatasets (argc, argv, aliases, names, datasets))
    return false;
  if (datasets.size () != 1) {
    pcl::console::print_error ("this program takes one dataset, not %zu\n", datasets.size ());
    return false;
  }
  name = names[0];
  dataset = std::move (datasets[0]);
  return true;
}

}  // namespace program
}  // namespace symmatch
}  // namespace pcl
