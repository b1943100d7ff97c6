#pragma once

#include <pcl/symmatch/embedding_correspondence_estimation.h>
#include <pcl/symmatch/embedding_estimation.h>
#include <pcl/symmatch/model_file.h>

#include <pcl/console/print.h>
#include <pcl/registration/correspondence_estimation.h>

#include <cmath>

namespace pcl {
namespace symmatch {

template <typename PointT, typename DescriptorT>
bool
EmbeddingCorrespondenceEstimation<PointT, DescriptorT>::setModel (const EmbeddingModel::ConstPtr& model)
{
  if (!model || model->getEmbeddingSize () != DescriptorT::descriptorSize ()) {
    PCL_ERROR (
        "[pcl::symmatch::EmbeddingCorrespondenceEstimation::setModel] the model's embedding size (%d) is not the "
        "descriptor's (%d)\n",
        model ? model->getEmbeddingSize () : 0, DescriptorT::descriptorSize ());
    return false;
  }
  model_ = model;
  return true;
}

template <typename PointT, typename DescriptorT>
bool
EmbeddingCorrespondenceEstimation<PointT, DescriptorT>::loadModel (const std::string& path)
{
  std::string error;
  const EmbeddingModel::Ptr model = pcl::symmatch::loadModel (path, error);
  if (!model) {
    PCL_ERROR ("[pcl::symmatch::EmbeddingCorrespondenceEstimation::loadModel] %s\n", error.c_str ());
    return false;
  }
  return setModel (model);
}

template <typename PointT, typename DescriptorT>
bool
EmbeddingCorrespondenceEstimation<PointT, DescriptorT>::compute (pcl::Correspondences& correspondences)
{
  correspondences.clear ();
  if (!model_ || !source_ || !target_ || source_->empty () || target_->empty ()) {
    PCL_ERROR (
        "[pcl::symmatch::EmbeddingCorrespondenceEstimation::compute] needs a model and non-empty source and target "
        "clouds\n");
    return false;
  }
  EmbeddingEstimation<PointT, DescriptorT> estimation;
  estimation.setModel (model_);
  estimation.setNumberOfThreads (threads_);
  estimation.setFrameChoice (frame_choice_);
  for (auto [cloud, descriptors] :
       {std::make_pair (source_, source_descriptors_), std::make_pair (target_, target_descriptors_)}) {
    estimation.setInputCloud (cloud);
    estimation.compute (*descriptors);
    if (descriptors->size () != cloud->size ())
      return false;  // the estimation said why
  }
  // The search skips what has no descriptor: non-finite source points are not queried.
  pcl::IndicesPtr valid (new pcl::Indices);
  for (std::size_t i = 0; i < source_descriptors_->size (); ++i)
    if (std::isfinite ((*source_descriptors_)[i].descriptor[0]))
      valid->push_back (pcl::index_t (i));
  pcl::registration::CorrespondenceEstimation<DescriptorT, DescriptorT> search;
  search.setInputTarget (target_descriptors_);
  search.setInputSource (source_descriptors_);
  search.setIndicesSource (valid);
  const double max_distance = double (max_distance_);
  if (reciprocal_)
    search.determineReciprocalCorrespondences (correspondences, max_distance);
  else
    search.determineCorrespondences (correspondences, max_distance);
  return true;
}

}  // namespace symmatch
}  // namespace pcl

#define PCL_INSTANTIATE_EmbeddingCorrespondenceEstimation(T, DescriptorT)                                              \
  template class pcl::symmatch::EmbeddingCorrespondenceEstimation<T, DescriptorT>;
