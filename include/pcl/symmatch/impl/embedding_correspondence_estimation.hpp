#pragma once

#include <pcl/symmatch/embedding_correspondence_estimation.h>
#include <pcl/symmatch/embedding_estimation.h>
#include <pcl/symmatch/matching/nearest_rows.h>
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
  estimation.setSubsetAveraging (averaging_);
  for (auto [cloud, descriptors] :
       {std::make_pair (source_, source_descriptors_), std::make_pair (target_, target_descriptors_)}) {
    estimation.setInputCloud (cloud);
    estimation.compute (*descriptors);
    if (descriptors->size () != cloud->size ())
      return false;  // the estimation said why
  }
  matchDescriptors (source_descriptors_, target_descriptors_, correspondences);
  return true;
}

template <typename PointT, typename DescriptorT>
void
EmbeddingCorrespondenceEstimation<PointT, DescriptorT>::matchDescriptors (const typename Descriptors::ConstPtr& source,
                                                                          const typename Descriptors::ConstPtr& target,
                                                                          pcl::Correspondences& correspondences) const
{
  correspondences.clear ();
  if (search_ == DescriptorSearch::PRODUCTS)
    searchByProducts (*source, *target, correspondences);
  else
    searchByTree (source, target, correspondences);
}

namespace detail {

/** \brief The indices of a cloud's finite descriptors. */
template <typename DescriptorT>
pcl::IndicesPtr
finiteDescriptors (const pcl::PointCloud<DescriptorT>& cloud)
{
  pcl::IndicesPtr indices (new pcl::Indices);
  for (std::size_t i = 0; i < cloud.size (); ++i)
    if (std::isfinite (cloud[i].descriptor[0]))
      indices->push_back (pcl::index_t (i));
  return indices;
}

/** \brief The descriptors of a cloud at some indices, as the rows of a matrix. */
template <typename DescriptorT>
Eigen::MatrixXf
descriptorRows (const pcl::PointCloud<DescriptorT>& cloud, const pcl::Indices& indices)
{
  const int size = DescriptorT::descriptorSize ();
  Eigen::MatrixXf rows (Eigen::Index (indices.size ()), size);
  for (Eigen::Index r = 0; r < rows.rows (); ++r)
    rows.row (r) =
        Eigen::Map<const Eigen::RowVectorXf> (cloud[std::size_t (indices[std::size_t (r)])].descriptor, size);
  return rows;
}

}  // namespace detail

template <typename PointT, typename DescriptorT>
void
EmbeddingCorrespondenceEstimation<PointT, DescriptorT>::searchByProducts (const Descriptors& source_descriptors,
                                                                          const Descriptors& target_descriptors,
                                                                          pcl::Correspondences& correspondences) const
{
  const pcl::IndicesPtr source_indices = detail::finiteDescriptors (source_descriptors),
                        target_indices = detail::finiteDescriptors (target_descriptors);
  const Eigen::MatrixXf source = detail::descriptorRows (source_descriptors, *source_indices),
                        target = detail::descriptorRows (target_descriptors, *target_indices);
  if (source.rows () == 0 || target.rows () == 0)
    return;
  std::vector<int> forward, backward;
  nearestRows (source, target, forward, int (threads_));
  if (reciprocal_)
    nearestRows (target, source, backward, int (threads_));
  // PCL's convention: squared distances, kept up to the square of the limit.
  const double max_squared = double (max_distance_) * double (max_distance_);
  correspondences.reserve (forward.size ());
  for (std::size_t i = 0; i < forward.size (); ++i) {
    const int j = forward[i];
    if (reciprocal_ && backward[std::size_t (j)] != int (i))
      continue;
    // Recomputed from the difference: the product form loses digits to cancellation.
    const float squared = (source.row (Eigen::Index (i)) - target.row (j)).squaredNorm ();
    if (double (squared) <= max_squared)
      correspondences.emplace_back ((*source_indices)[i], (*target_indices)[std::size_t (j)], squared);
  }
}

template <typename PointT, typename DescriptorT>
void
EmbeddingCorrespondenceEstimation<PointT, DescriptorT>::searchByTree (const typename Descriptors::ConstPtr& source,
                                                                      const typename Descriptors::ConstPtr& target,
                                                                      pcl::Correspondences& correspondences) const
{
  pcl::registration::CorrespondenceEstimation<DescriptorT, DescriptorT> search;
  search.setInputTarget (target);
  search.setInputSource (source);
  // Non-finite source points are not queried; the tree leaves non-finite targets out itself.
  search.setIndicesSource (detail::finiteDescriptors (*source));
  const double max_distance = double (max_distance_);
  if (reciprocal_)
    search.determineReciprocalCorrespondences (correspondences, max_distance);
  else
    search.determineCorrespondences (correspondences, max_distance);
}

}  // namespace symmatch
}  // namespace pcl

#define PCL_INSTANTIATE_EmbeddingCorrespondenceEstimation(T, DescriptorT)                                              \
  template class pcl::symmatch::EmbeddingCorrespondenceEstimation<T, DescriptorT>;
