#pragma once
// What the programs read: the shapes, the model and the dataset.

#include <pcl/symmatch/data/dataset.h>
#include <pcl/symmatch/embedding_model.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <string>
#include <utility>
#include <vector>

namespace pcl {
namespace symmatch {
namespace program {

/** \brief Reads a shape to embed (loadShape); refuses one whose points all coincide, as a
 * single point does, since it has no extent to normalise. False with a one-line error.
 */
bool
loadInputShape (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud);

/** \brief A default model's path (getDefaultModelPath () or getDefaultSymmetryModelPath ())
 * for a usage text.
 */
std::string
defaultModelText (const std::string& path);

/** \brief Loads a model that makes the programs' 20-dimensional descriptors; null on error. */
EmbeddingModel::Ptr
loadDescriptorModel (const std::string& path);

/** \brief Reads where the data is: -folder DIR (your own data, doc/evaluation.md), or
 * -dataset NAME (default faust_r) under -data DIR (default: the environment variable
 * SYMMATCH_DATA); each may be a comma-separated list (a training run on several datasets).
 * A name in aliases is read as the dataset it maps to (faust_n: faust_r, which the caller
 * then makes noisy); names get the names as given. False with a one-line error.
 */
bool
readDatasets (int argc, char** argv, const std::vector<std::pair<std::string, std::string>>& aliases,
              std::vector<std::string>& names, std::vector<DatasetDescription>& datasets);

/** \brief readDatasets for a program that takes one dataset; more is a one-line error. */
bool
readDataset (int argc, char** argv, const std::vector<std::pair<std::string, std::string>>& aliases, std::string& name,
             DatasetDescription& dataset);

}  // namespace program
}  // namespace symmatch
}  // namespace pcl
