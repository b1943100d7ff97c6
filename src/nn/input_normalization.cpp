#include <pcl/symmatch/nn/input_normalization.h>

#include <pcl/console/print.h>

#include <cmath>

namespace pcl {
namespace symmatch {

bool
InputNormalization::isValid (std::string& reason) const
{
  if (mode != Mode::NONE && mode != Mode::CENTROID_RMS) {
    reason = "unknown input normalisation mode " + std::to_string (std::uint32_t (mode));
    return false;
  }
  if (!std::isfinite (target_rms) || target_rms <= 0.0f) {
    reason = "input normalisation scale must be positive and finite";
    return false;
  }
  return true;
}

bool
InputNormalization::apply (const Eigen::MatrixXf& points, Eigen::MatrixXf& normalized) const
{
  if (points.rows () == 0 || points.cols () != 3) {
    PCL_ERROR ("[pcl::symmatch::InputNormalization::apply] expected a non-empty n x 3 cloud\n");
    return false;
  }
  if (!points.allFinite ()) {
    PCL_ERROR ("[pcl::symmatch::InputNormalization::apply] the cloud has non-finite coordinates\n");
    return false;
  }
  if (mode == Mode::NONE) {
    normalized = points;
    return true;
  }
  // Accumulate in double: a cloud far from the origin would otherwise lose its shape.
  const Eigen::MatrixXd p = points.cast<double> ();
  const Eigen::RowVector3d centroid = p.colwise ().mean ();
  const Eigen::MatrixXd centred = p.rowwise () - centroid;
  const double rms = std::sqrt (centred.squaredNorm () / double (p.rows ()));
  if (!(rms > 0.0) || !std::isfinite (rms)) {
    PCL_ERROR ("[pcl::symmatch::InputNormalization::apply] the cloud has no extent (all points coincide)\n");
    return false;
  }
  normalized = (centred * (double (target_rms) / rms)).cast<float> ();
  return true;
}

}  // namespace symmatch
}  // namespace pcl
