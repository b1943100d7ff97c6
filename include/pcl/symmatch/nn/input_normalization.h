#pragma once

#include <pcl/symmatch/eigen_abi.h>

#include <cstdint>
#include <string>

namespace pcl {
namespace symmatch {

/** \brief How a cloud is brought to the frame the network was trained in; stored with the
 * model so that descriptors do not depend on where a cloud sits or in which unit it is.
 * \ingroup symmatch
 */
struct InputNormalization
{
  enum class Mode : std::uint32_t
  {
    NONE = 0,         //!< coordinates are used as they are
    CENTROID_RMS = 1  //!< centre on the centroid, scale the RMS distance to it to target_rms
  };

  Mode mode = Mode::CENTROID_RMS;
  float target_rms = 1.0f;

  /** \brief False (with a reason) for an unknown mode or a non-positive or non-finite scale. */
  bool
  isValid (std::string& reason) const;

  /** \brief The normalised copy of points (n x 3). Returns false for an empty cloud, a
   * non-finite coordinate, or (CENTROID_RMS) a cloud whose points all coincide.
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
