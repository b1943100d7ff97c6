#pragma once

#include <pcl/symmatch/embedding_estimation.h>
#include <pcl/symmatch/model_file.h>

#include <pcl/common/point_tests.h>
#include <pcl/console/print.h>
// Feature is precompiled by PCL for its own output types only; its compute () is needed here.
#include <pcl/features/impl/feature.hpp>

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pcl {
namespace symmatch {

template <typename PointInT, typename PointOutT>
bool
EmbeddingEstimation<PointInT, PointOutT>::setModel (const EmbeddingModel::ConstPtr& model)
{
  model_.reset ();
  if (!model)
    return false;
  if (model->getEmbeddingSize () != PointOutT::descriptorSize ()) {
    PCL_ERROR ("[pcl::symmatch::%s::setModel] The model's descriptors have %d values, the output point type %d; "
               "model refused.\n",
               getClassName ().c_str (), model->getEmbeddingSize (), PointOutT::descriptorSize ());
    return false;
  }
  model_ = model;
  return true;
}

template <typename PointInT, typename PointOutT>
bool
EmbeddingEstimation<PointInT, PointOutT>::loadModel (const std::string& path)
{
  std::string error;
  const EmbeddingModel::ConstPtr model = pcl::symmatch::loadModel (path, error);
  if (!model) {
    PCL_ERROR ("[pcl::symmatch::%s::loadModel] %s\n", getClassName ().c_str (), error.c_str ());
    model_.reset ();
    return false;
  }
  return setModel (model);
}

template <typename PointInT, typename PointOutT>
void
EmbeddingEstimation<PointInT, PointOutT>::setNumberOfThreads (unsigned int nr_threads)
{
  if (nr_threads == 0)
#ifdef _OPENMP
    threads_ = static_cast<unsigned int> (omp_get_num_procs ());
#else
    threads_ = 1;
#endif
  else
    threads_ = nr_threads;
}

template <typename PointInT, typename PointOutT>
bool
EmbeddingEstimation<PointInT, PointOutT>::initCompute ()
{
  if (!PCLBase<PointInT>::initCompute ()) {
    PCL_ERROR ("[pcl::symmatch::%s::initCompute] Init failed.\n", getClassName ().c_str ());
    return false;
  }
  if (input_->empty ()) {
    PCL_ERROR ("[pcl::symmatch::%s::compute] The input cloud is empty.\n", getClassName ().c_str ());
    return false;
  }
  if (!model_) {
    PCL_ERROR ("[pcl::symmatch::%s::compute] No model; call setModel or loadModel first.\n", getClassName ().c_str ());
    return false;
  }
  // The model is shared: whoever owns it mutably may have replaced it since setModel.
  if (model_->getEmbeddingSize () != PointOutT::descriptorSize ()) {
    PCL_ERROR ("[pcl::symmatch::%s::compute] The model's descriptors have %d values, the output point type %d.\n",
               getClassName ().c_str (), model_->getEmbeddingSize (), PointOutT::descriptorSize ());
    return false;
  }
  const auto out_of_range = [this] (index_t index) { return index < 0 || std::size_t (index) >= input_->size (); };
  if (std::any_of (indices_->begin (), indices_->end (), out_of_range)) {
    PCL_ERROR ("[pcl::symmatch::%s::compute] An index is outside the input cloud (%zu points).\n",
               getClassName ().c_str (), static_cast<std::size_t> (input_->size ()));
    return false;
  }
  if (!surface_) {
    fake_surface_ = true;
    surface_ = input_;
  }
  return true;
}

template <typename PointInT, typename PointOutT>
void
EmbeddingEstimation<PointInT, PointOutT>::computeFeature (PointCloudOut& output)
{
  // The points the network sees, and for each output point its row among them (-1: NaN).
  std::vector<const PointInT*> embedded;
  embedded.reserve (surface_->size ());
  std::vector<int> surface_rows (surface_->size (), -1);
  for (std::size_t i = 0; i < surface_->size (); ++i)
    if (isXYZFinite ((*surface_)[i])) {
      surface_rows[i] = static_cast<int> (embedded.size ());
      embedded.push_back (&(*surface_)[i]);
    }

  std::vector<int> rows (indices_->size (), -1);
  if (surface_ == input_) {
    for (std::size_t i = 0; i < indices_->size (); ++i)
      rows[i] = surface_rows[(*indices_)[i]];
  }
  else {
    // Exact coordinates identify the input points that are surface points; the others are
    // appended, each distinct one once.
    std::map<std::array<float, 3>, int> row_of_position;
    for (std::size_t r = 0; r < embedded.size (); ++r)
      row_of_position.emplace (std::array<float, 3>{embedded[r]->x, embedded[r]->y, embedded[r]->z},
                               static_cast<int> (r));
    for (std::size_t i = 0; i < indices_->size (); ++i) {
      const PointInT& p = (*input_)[(*indices_)[i]];
      if (!isXYZFinite (p))
        continue;
      const auto found =
          row_of_position.emplace (std::array<float, 3>{p.x, p.y, p.z}, static_cast<int> (embedded.size ()));
      if (found.second)
        embedded.push_back (&p);
      rows[i] = found.first->second;
    }
  }

  const auto fail = [&output] {
    output.width = output.height = 0;
    output.clear ();
    output.is_dense = false;
  };
  if (embedded.empty ()) {
    PCL_ERROR ("[pcl::symmatch::%s::compute] No point with finite coordinates to embed.\n", getClassName ().c_str ());
    fail ();
    return;
  }
  Eigen::MatrixXf points (embedded.size (), 3);
  for (std::size_t r = 0; r < embedded.size (); ++r)
    points.row (r) << embedded[r]->x, embedded[r]->y, embedded[r]->z;
  Eigen::MatrixXf embedding;
  if (!model_->embed (points, embedding, static_cast<int> (threads_), nullptr, frame_choice_, averaging_)) {
    PCL_ERROR ("[pcl::symmatch::%s::compute] The model cannot embed the cloud.\n", getClassName ().c_str ());
    fail ();
    return;
  }

  constexpr int k = PointOutT::descriptorSize ();
  output.is_dense = true;
  for (std::size_t i = 0; i < rows.size (); ++i) {
    float* descriptor = output[i].descriptor;
    if (rows[i] < 0) {
      std::fill_n (descriptor, k, std::numeric_limits<float>::quiet_NaN ());
      output.is_dense = false;
    }
    else
      for (int j = 0; j < k; ++j)
        descriptor[j] = embedding (rows[i], j);
  }
}

}  // namespace symmatch
}  // namespace pcl

#define PCL_INSTANTIATE_EmbeddingEstimation(T, OutT) template class pcl::symmatch::EmbeddingEstimation<T, OutT>;
