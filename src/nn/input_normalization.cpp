#include <pcl/symmatch/nn/input_normalization.h>
#include <pcl/symmatch/nn/principal_frame.h>

#include <pcl/console/print.h>

#include <cmath>

namespace pcl {
namespace symmatch {

Eigen::MatrixXf
InputTransform::apply (const Eigen::MatrixXf& points) const
{
  const Eigen::MatrixXd centred = points.cast<double> ().rowwise () - centroid.transpose ();
  return ((centred * rotation.transpose ()) * scale).cast<float> ();
}

bool
InputNormalization::isValid (std::string& reason) const
{
  if (mode != Mode::NONE && mode != Mode::CENTROID_RMS && mode != Mode::PRINCIPAL_FRAME) {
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
InputNormalization::candidates (const Eigen::MatrixXf& points, std::vector<InputTransform>& transforms,
                                 int threads) const
{
  transforms.clear ();
  if (points.rows () == 0 || points.cols () != 3) {
    PCL_ERROR ("[pcl::symmatch::InputNormalization::candidates] expected a non-empty n x 3 cloud\n");
    return false;
  }
  if (!points.allFinite ()) {
    PCL_ERROR ("[pcl::symmatch::InputNormalization::candidates] the cloud has non-finite coordinates\n");
    return false;
  }
  const char* no_extent = "[pcl::symmatch::InputNormalization::candidates] the cloud has no extent (all points "
                          "coincide)\n";
  if (mode == Mode::NONE) {
    transforms.emplace_back ();
    return true;
  }
  if (mode == Mode::CENTROID_RMS) {
    // Accumulate in double: a cloud far from the origin would otherwise lose its shape.
    const Eigen::MatrixXd p = points.cast<double> ();
    InputTransform transform;
    transform.centroid = p.colwise ().mean ().transpose ();
    const double rms = std::sqrt ((p.rowwise () - transform.centroid.transpose ()).squaredNorm () / double (p.rows ()));
    if (!(rms > 0.0) || !std::isfinite (rms)) {
      PCL_ERROR (no_extent);
      return false;
    }
    transform.scale = double (target_rms) / rms;
    transforms.push_back (transform);
    return true;
  }
  PrincipalFrame frame;
  if (!computePrincipalFrame (points, frame, threads)) {
    PCL_ERROR (no_extent);
    return false;
  }
  for (const Eigen::Matrix3d& turn : principalFrameTurns ()) {
    InputTransform transform;
    transform.rotation = turn * frame.axes;
    transform.centroid = frame.centroid;
    transform.scale = double (target_rms) / frame.rms;
    transforms.push_back (transform);
  }
  return true;
}

bool
InputNormalization::apply (const Eigen::MatrixXf& points, Eigen::MatrixXf& normalized) const
{
  std::vector<InputTransform> transforms;
  if (!candidates (points, transforms))
    return false;
  normalized = transforms.front ().apply (points);
  return true;
}

}  // namespace symmatch
}  // namespace pcl
