#pragma once

#include <pcl/symmatch/embedding_correspondence_estimation.h>

#include <vector>

namespace pcl {
namespace symmatch {

/** \brief A cloud's left/right self-map from the learned embedding: the cloud is reflected
 * along an axis through its centroid (x by default, the axis the models are trained with),
 * both are embedded, and each point is matched to its nearest neighbour among the reflected
 * cloud's descriptors. The reflection keeps the point order, so the match is an index of the
 * cloud itself: the index of the point symmetric to it. The installed model for this task is
 * getDefaultSymmetryModelPath () (pcl/symmatch/default_model.h), trained with mirror images.
 *
 * With a model that normalises into the principal frame, the axis does not matter: every
 * reflection is any other one turned, and the model turns each cloud into its own frame, so
 * the shape's symmetry is found in whatever frame the cloud is. getSymmetryPlane then tells
 * which plane it is.
 * \ingroup symmatch
 */
template <typename PointT, typename DescriptorT = pcl::SymmatchSignature20>
class SymmetryEstimation
{
public:
  using Ptr = shared_ptr<SymmetryEstimation<PointT, DescriptorT>>;
  using ConstPtr = shared_ptr<const SymmetryEstimation<PointT, DescriptorT>>;
  using PointCloud = pcl::PointCloud<PointT>;

  bool
  setModel (const EmbeddingModel::ConstPtr& model)
  {
    return matcher_.setModel (model);
  }
  bool
  loadModel (const std::string& path)
  {
    return matcher_.loadModel (path);
  }

  void
  setInputCloud (const typename PointCloud::ConstPtr& cloud)
  {
    cloud_ = cloud;
  }

  /** \brief The reflection axis: 0 = x (default), 1 = y, 2 = z. Returns false for another value. */
  bool
  setAxis (int axis);
  int
  getAxis () const
  {
    return axis_;
  }

  void
  setNumberOfThreads (unsigned int threads)
  {
    matcher_.setNumberOfThreads (threads);
  }

  /** \brief Largest Euclidean distance between a point's descriptor and its partner's in the
   * mirror image (default: no limit); a point whose nearest one is farther, as when its
   * partner is missing from a partial cloud, gets no correspondence and -1 in the map.
   */
  void
  setMaxDescriptorDistance (float distance)
  {
    matcher_.setMaxDescriptorDistance (distance);
  }
  float
  getMaxDescriptorDistance () const
  {
    return matcher_.getMaxDescriptorDistance ();
  }

  /** \brief How the cloud and its mirror image are turned (EmbeddingEstimation::setFrameChoice). */
  void
  setFrameChoice (FrameChoice choice)
  {
    matcher_.setFrameChoice (choice);
  }

  /** \brief Test-time averaging of the cloud's and its mirror image's embeddings
   * (EmbeddingEstimation::setSubsetAveraging).
   */
  void
  setSubsetAveraging (const SubsetAveraging& averaging)
  {
    matcher_.setSubsetAveraging (averaging);
  }

  /** \brief The symmetry plane of the last compute's map (fitSymmetryPlane): (n, d), n a unit
   * normal, n.p + d = 0 on the plane; zero when the map joins no two distinct points.
   */
  const Eigen::Vector4f&
  getSymmetryPlane () const
  {
    return plane_;
  }

  /** \brief Correspondences (index_query: a point, index_match: its symmetric point) and the
   * same as a map with one entry per point (-1 for non-finite points). Returns false
   * (PCL_ERROR) without a model or cloud, or when the cloud has no finite point.
   */
  bool
  compute (pcl::Correspondences& correspondences, std::vector<int>& self_map);

private:
  EmbeddingCorrespondenceEstimation<PointT, DescriptorT> matcher_;
  typename PointCloud::ConstPtr cloud_;
  int axis_ = 0;
  Eigen::Vector4f plane_ = Eigen::Vector4f::Zero ();
};

}  // namespace symmatch
}  // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl/symmatch/impl/symmetry_estimation.hpp>

#include <pcl/memory.h>

#endif
