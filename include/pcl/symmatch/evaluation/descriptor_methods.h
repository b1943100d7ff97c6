#pragma once
// The methods the evaluation compares, each as a per-point descriptor matched by nearest
// neighbour: the learned embedding, PCL's FPFH and SHOT, and centred coordinates (the
// trivial baseline: the nearest point in 3D once both shapes are centred).

#include <pcl/symmatch/eigen_abi.h>
#include <pcl/symmatch/embedding_model.h>

#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Core>

#include <string>

namespace pcl {
namespace symmatch {

/** \brief A per-point descriptor the evaluation can match with.
 * \ingroup symmatch
 */
enum class DescriptorMethod
{
  LEARNED,
  FPFH,
  SHOT,
  TRIVIAL
};

/** \brief What the descriptors need: the model, and the radii as fractions of a length
 * unit given per shape (the evaluation uses sqrt (surface area), which an isometry keeps).
 * \ingroup symmatch
 */
struct DescriptorOptions
{
  /** \brief The model of DescriptorMethod::LEARNED (20-dimensional embeddings). */
  EmbeddingModel::ConstPtr model;
  /** \brief How a principal-frame model turns each cloud (FrameChoice::INPUT_AXES: the cloud's
   * own axes, for data that stands as the model's training shapes did).
   */
  FrameChoice frame_choice = FrameChoice::CHOOSE;
  /** \brief Test-time averaging of the learned descriptors (SubsetAveraging). */
  SubsetAveraging averaging;
  /** \brief Radius of the normals of FPFH and SHOT, times the unit. */
  double normal_radius = 0.03;
  /** \brief FPFH radius, times the unit. */
  double fpfh_radius = 0.2;
  /** \brief SHOT radius, times the unit. */
  double shot_radius = 0.15;
  /** \brief Threads of the estimators (0: all cores). */
  int threads = 0;
};

/** \brief Reads a method's name ("learned", "fpfh", "shot" or "trivial"); false for another. */
bool
parseDescriptorMethod (const std::string& name, DescriptorMethod& method);

/** \brief The name parseDescriptorMethod reads as method. */
std::string
descriptorMethodName (DescriptorMethod method);

/** \brief The descriptors of cloud, one row per point, with the radii of options times unit.
 *
 * A point that FPFH or SHOT cannot describe (too few neighbours in the radius) gets zeros,
 * so that it still gets a match, as a user's pipeline would give it. Normals point away
 * from the centroid, the outside of a closed body. DescriptorMethod::LEARNED needs
 * options.model. Returns false with a one-line reason when the estimation fails.
 */
bool
describePoints (DescriptorMethod method, const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, double unit,
                const DescriptorOptions& options, Eigen::MatrixXf& rows, std::string& error);

}  // namespace symmatch
}  // namespace pcl
