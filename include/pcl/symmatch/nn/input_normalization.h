#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

namespace pcl {
namespace symmatch {

/** \brief A similarity from a cloud's coordinates to the network's: q = scale * rotation * (p - centroid).
 * \ingroup symmatch
 */
struct InputTransform
{
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity ();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero ();
  double scale = 1.0;

  /** \brief The transformed copy of points (n x 3), computed in double. */
  Eigen::MatrixXf
  apply (const Eigen::MatrixXf& points) const;
};

/** \brief How a cloud is brought to the frame the network was trained in; stored with the
 * model so that descriptors do not depend on where a cloud sits, in which unit it is and
 * (PRINCIPAL_FRAME) how it is turned.
 * \ingroup symmatch
 */
struct InputNormalization
{
  enum class Mode : std::uint32_t
  {
    NONE = 0,          //!< coordinates are used as they are
    CENTROID_RMS = 1,  //!< centre on the centroid, scale the RMS distance to it to target_rms
    /** centre, turn into the cloud's principal frame (PrincipalFrame) and scale its RMS to
     * target_rms; of the frame's turns (principalFrameTurns) the model picks one
     * (EmbeddingModel::embed)
     */
    PRINCIPAL_FRAME = 2
  };

  Mode mode = Mode::CENTROID_RMS;
  float target_rms = 1.0f;

  /** \brief False (with a reason) for an unknown mode or a non-positive or non-finite scale. */
  bool
  isValid (std::string& reason) const;

  /** \brief The transforms this normalisation may bring points (n x 3) to the network by: one
   * for NONE and CENTROID_RMS; for PRINCIPAL_FRAME one per principalFrameTurns, in its order.
   * Returns false (PCL_ERROR) for an empty cloud, a non-finite coordinate, or (CENTROID_RMS,
   * PRINCIPAL_FRAME) a cloud whose points all coincide. threads: those of the principal
   * frame's neighbour search.
   */
  bool
  candidates (const Eigen::MatrixXf& points, std::vector<InputTransform>& transforms, int threads = 1) const;

  /** \brief The normalised copy of points (n x 3) by the first of candidates (the only one but
   * for PRINCIPAL_FRAME). Returns false as candidates does.
   */
  bool
  apply (const Eigen::MatrixXf& points, Eigen::MatrixXf& normalized) const;

  bool
  operator== (const InputNormalization& other) const
  {
    return mode == other.mode && target_rms == other.target_rms;
  }
};

}  // namespace symmatch
}  // namespace pcl
