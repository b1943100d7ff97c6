#pragma once

#include <pcl/symmatch/embedding_model.h>
#include <pcl/symmatch/point_types.h>

#include <pcl/correspondence.h>
#include <pcl/memory.h>
#include <pcl/point_cloud.h>

#include <limits>
#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief A maximum descriptor distance (setMaxDescriptorDistance) for "no match" answers:
 * a point whose nearest descriptor is farther has, most likely, no true match in the other
 * cloud (a part a partial scan lacks). Chosen for the installed default model on partial
 * pairs of its training shapes, where it balanced the precision and the recall of the
 * matches kept (doc/evaluation.md, "No-match answers"); a model trained otherwise may want
 * another.
 */
constexpr float default_no_match_distance = 0.5f;

/** \brief How EmbeddingCorrespondenceEstimation finds a descriptor's nearest neighbour. */
enum class DescriptorSearch
{
  /** Exact, by blocked matrix products of the descriptors (nearestRows): in their 20
   * dimensions a k-d tree scans most of the cloud anyway, and products scan faster
   * (doc/benchmarks.md, "Descriptor search and matching from files"). */
  PRODUCTS,
  /** PCL's KdTreeFLANN, through pcl::registration::CorrespondenceEstimation. */
  KDTREE
};

/** \brief Correspondences between two clouds from the learned embedding: each source point
 * is matched to its nearest target point in descriptor space (by default an exact search by
 * matrix products, or PCL's KdTree: setDescriptorSearch), optionally only mutual matches and
 * only matches closer than a maximum descriptor distance.
 *
 * Correspondence::index_query is a source index, index_match a target index, distance the
 * squared Euclidean descriptor distance (PCL's convention). Source points with a
 * non-finite coordinate get no correspondence.
 * \ingroup symmatch
 */
template <typename PointT, typename DescriptorT = pcl::SymmatchSignature20>
class EmbeddingCorrespondenceEstimation
{
public:
  using Ptr = shared_ptr<EmbeddingCorrespondenceEstimation<PointT, DescriptorT>>;
  using ConstPtr = shared_ptr<const EmbeddingCorrespondenceEstimation<PointT, DescriptorT>>;
  using PointCloud = pcl::PointCloud<PointT>;
  using Descriptors = pcl::PointCloud<DescriptorT>;

  /** \brief Returns false (PCL_ERROR) when the model's embedding size is not the descriptor's. */
  bool
  setModel (const EmbeddingModel::ConstPtr& model);
  /** \brief Loads a model file; false (PCL_ERROR with the reason) when it cannot be used. */
  bool
  loadModel (const std::string& path);
  EmbeddingModel::ConstPtr
  getModel () const
  {
    return model_;
  }

  void
  setInputSource (const typename PointCloud::ConstPtr& cloud)
  {
    source_ = cloud;
  }
  void
  setInputTarget (const typename PointCloud::ConstPtr& cloud)
  {
    target_ = cloud;
  }

  /** \brief Keep only matches that are each other's nearest neighbour (default false). */
  void
  setReciprocal (bool reciprocal)
  {
    reciprocal_ = reciprocal;
  }
  bool
  getReciprocal () const
  {
    return reciprocal_;
  }

  /** \brief Largest Euclidean distance between matched descriptors (default: no limit). */
  void
  setMaxDescriptorDistance (float distance)
  {
    max_distance_ = distance;
  }
  float
  getMaxDescriptorDistance () const
  {
    return max_distance_;
  }

  /** \brief How nearest descriptors are found (default DescriptorSearch::PRODUCTS). Both
   * are exact; they differ only in speed and, between equally near descriptors, in which
   * one they pick.
   */
  void
  setDescriptorSearch (DescriptorSearch search)
  {
    search_ = search;
  }
  DescriptorSearch
  getDescriptorSearch () const
  {
    return search_;
  }

  /** \brief Threads of the embedding and of the search by products (0: all cores). */
  void
  setNumberOfThreads (unsigned int threads)
  {
    threads_ = threads;
  }

  /** \brief How both clouds are turned (EmbeddingEstimation::setFrameChoice). */
  void
  setFrameChoice (FrameChoice choice)
  {
    frame_choice_ = choice;
  }

  /** \brief Test-time averaging of both clouds' embeddings
   * (EmbeddingEstimation::setSubsetAveraging).
   */
  void
  setSubsetAveraging (const SubsetAveraging& averaging)
  {
    averaging_ = averaging;
  }

  /** \brief Embeds both clouds and matches them. Returns false (PCL_ERROR) without a model,
   * without both clouds, or when a cloud has no finite point.
   */
  bool
  compute (pcl::Correspondences& correspondences);

  /** \brief Matches two clouds of descriptors computed already (as compute () does once it
   * has embedded its clouds), with this estimator's search, reciprocity and distance limit.
   * Rows with a non-finite value neither match nor are matched.
   */
  void
  matchDescriptors (const typename Descriptors::ConstPtr& source, const typename Descriptors::ConstPtr& target,
                    pcl::Correspondences& correspondences) const;

  /** \brief The descriptors of the last compute (NaN rows for non-finite points). */
  const Descriptors&
  getSourceDescriptors () const
  {
    return *source_descriptors_;
  }
  const Descriptors&
  getTargetDescriptors () const
  {
    return *target_descriptors_;
  }

private:
  void
  searchByProducts (const Descriptors& source, const Descriptors& target, pcl::Correspondences& correspondences) const;
  void
  searchByTree (const typename Descriptors::ConstPtr& source, const typename Descriptors::ConstPtr& target,
                pcl::Correspondences& correspondences) const;

  EmbeddingModel::ConstPtr model_;
  typename PointCloud::ConstPtr source_, target_;
  DescriptorSearch search_ = DescriptorSearch::PRODUCTS;
  bool reciprocal_ = false;
  float max_distance_ = std::numeric_limits<float>::max ();
  unsigned int threads_ = 0;
  FrameChoice frame_choice_ = FrameChoice::CHOOSE;
  SubsetAveraging averaging_;
  // Shared with the search of the last compute, so handing them over needs no copy.
  typename Descriptors::Ptr source_descriptors_ = std::make_shared<Descriptors> (),
                            target_descriptors_ = std::make_shared<Descriptors> ();
};

/** \brief For each point, the index it is matched to, or -1 (a map of a cloud's size). */
std::vector<int>
toIndexMap (const pcl::Correspondences& correspondences, std::size_t size);

}  // namespace symmatch
}  // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl/symmatch/impl/embedding_correspondence_estimation.hpp>
#endif
