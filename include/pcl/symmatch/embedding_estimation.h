#pragma once

#include <pcl/symmatch/embedding_model.h>
#include <pcl/symmatch/point_types.h>

#include <pcl/features/feature.h>

#include <string>

namespace pcl {
namespace symmatch {

/** \brief EmbeddingEstimation computes the learned per-point embedding of an EmbeddingModel
 * (a PointNet, see doc/numeric_core.md) as a PCL feature: one descriptor of k values per
 * point, with PointOutT one of pcl::SymmatchSignature20, 40, 60 (k must match the model).
 * Correspondences are nearest neighbours in descriptor space, e.g. with
 * pcl::registration::CorrespondenceEstimation.
 *
 * PointNet describes a point in the context of the whole shape (its max-pool sees every
 * point), so there is no neighbourhood: setKSearch, setRadiusSearch and setSearchMethod are
 * ignored. What the network sees:
 *   - without a search surface (or with the input cloud as the surface), the input cloud;
 *     output row i is the row of input point (*indices)[i] in the embedding of that cloud, so
 *     setIndices selects rows and does not change them;
 *   - with a different search surface, the surface points followed by each distinct input
 *     point (of the indices) that is not also a surface point. An input point that is a
 *     surface point (e.g. a keypoint picked from the surface) gets exactly that surface
 *     point's descriptor; the others are described as part of the shape, to which they add a
 *     little (they take part in the max-pool and the model's input normalisation).
 *
 * Only x, y and z of the input are read (a PointNormal's normal is not).
 *
 * Points with a non-finite coordinate are left out of the cloud the network sees, so they do
 * not change any other descriptor; the output row of such an input point is NaN and the
 * output is then not dense. The model's input normalisation makes descriptors independent of
 * the cloud's position and unit.
 *
 * compute() reports with PCL_ERROR and returns an empty output (is_dense false when the
 * failure is in the data) when there is no input, no model, an index out of range, or nothing
 * the model can embed (no finite point, all points in one place).
 *
 * One model may be shared by any number of estimators, also running in different threads:
 * the model is only read.
 * \ingroup symmatch
 */
template <typename PointInT, typename PointOutT>
class EmbeddingEstimation : public Feature<PointInT, PointOutT>
{
public:
  using Ptr = shared_ptr<EmbeddingEstimation<PointInT, PointOutT>>;
  using ConstPtr = shared_ptr<const EmbeddingEstimation<PointInT, PointOutT>>;
  using PointCloudIn = typename Feature<PointInT, PointOutT>::PointCloudIn;
  using PointCloudOut = typename Feature<PointInT, PointOutT>::PointCloudOut;

  /** \brief Constructor.
   * \param[in] nr_threads threads of the network (0: as many as processors)
   */
  explicit EmbeddingEstimation (unsigned int nr_threads = 0)
  {
    feature_name_ = "EmbeddingEstimation";
    setNumberOfThreads (nr_threads);
  }

  /** \brief Sets the model, shared and only read. A model whose embedding size is not
   * PointOutT::descriptorSize () is refused with PCL_ERROR.
   * \return true if the model is set; false (the estimator then has no model) for a refused
   * model or nullptr
   */
  bool
  setModel (const EmbeddingModel::ConstPtr& model);

  /** \brief The model, or nullptr. */
  EmbeddingModel::ConstPtr
  getModel () const
  {
    return model_;
  }

  /** \brief Reads a model file (pcl::symmatch::loadModel) and sets it (setModel).
   * \return false, with PCL_ERROR giving the reason, when the file cannot be loaded or the
   * model is refused; the estimator then has no model
   */
  bool
  loadModel (const std::string& path);

  /** \brief Sets the number of threads the network runs on.
   * \param[in] nr_threads the number of threads (0: as many as processors, omp_get_num_procs)
   */
  void
  setNumberOfThreads (unsigned int nr_threads = 0);

  unsigned int
  getNumberOfThreads () const
  {
    return threads_;
  }

  /** \brief How a model that normalises into the principal frame turns the cloud (default
   * FrameChoice::CHOOSE: the cloud may stand any way). FrameChoice::INPUT_AXES keeps the
   * cloud's own axes, for data already standing as the model's training shapes stood; the
   * other models always keep them.
   */
  void
  setFrameChoice (FrameChoice choice)
  {
    frame_choice_ = choice;
  }
  FrameChoice
  getFrameChoice () const
  {
    return frame_choice_;
  }

  /** \brief Test-time averaging over random parts of the cloud (SubsetAveraging; default
   * none). compute () reports negative rounds or fewer than one point per part with
   * PCL_ERROR and an empty output.
   */
  void
  setSubsetAveraging (const SubsetAveraging& averaging)
  {
    averaging_ = averaging;
  }
  const SubsetAveraging&
  getSubsetAveraging () const
  {
    return averaging_;
  }

protected:
  using Feature<PointInT, PointOutT>::feature_name_;
  using Feature<PointInT, PointOutT>::getClassName;
  using Feature<PointInT, PointOutT>::indices_;
  using Feature<PointInT, PointOutT>::input_;
  using Feature<PointInT, PointOutT>::surface_;
  using Feature<PointInT, PointOutT>::fake_surface_;

  /** \brief Checks the input, the indices and the model and sets up the surface; needs no
   * neighbourhood parameters and no search tree, unlike Feature::initCompute.
   */
  bool
  initCompute () override;

private:
  /** \brief Embeds the cloud described in the class documentation and copies the rows of the
   * requested points to output.
   */
  void
  computeFeature (PointCloudOut& output) override;

  EmbeddingModel::ConstPtr model_;
  unsigned int threads_ = 1;
  FrameChoice frame_choice_ = FrameChoice::CHOOSE;
  SubsetAveraging averaging_;
};

}  // namespace symmatch
}  // namespace pcl

#ifdef PCL_NO_PRECOMPILE
#include <pcl/symmatch/impl/embedding_estimation.hpp>
#endif
