#include <pcl/symmatch/nn/principal_frame.h>

#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <vector>

namespace pcl {
namespace symmatch {

namespace {

/** \brief Per point, the surface it stands for: its squared distance to its
 * principal_frame_neighbours-th neighbour, capped at principal_frame_weight_cap medians.
 * Equal weights when the cloud is too small to have that many neighbours.
 */
std::vector<double>
surfaceWeights (const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, int threads)
{
  const std::size_t n = cloud->size ();
  std::vector<double> weights (n, 1.0);
  if (n <= std::size_t (principal_frame_neighbours))
    return weights;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud (cloud);
#pragma omp parallel num_threads(threads < 1 ? 1 : threads)
  {
    std::vector<int> found;
    std::vector<float> squared;
#pragma omp for schedule(static)
    for (std::ptrdiff_t i = 0; i < std::ptrdiff_t (n); ++i) {
      // The point itself comes first (distance 0), so k + 1 are asked for.
      tree.nearestKSearch ((*cloud)[std::size_t (i)], principal_frame_neighbours + 1, found, squared);
      weights[std::size_t (i)] = squared.empty () ? 0.0 : double (squared.back ());
    }
  }
  std::vector<double> sorted = weights;
  std::nth_element (sorted.begin (), sorted.begin () + n / 2, sorted.end ());
  const double median = sorted[n / 2];
  // Coincident points (a median of zero) say nothing of the surface: equal weights then.
  if (!(median > 0.0))
    return std::vector<double> (n, 1.0);
  for (double& w : weights)
    w = std::max (std::min (w, principal_frame_weight_cap * median), 1e-3 * median);
  return weights;
}

}  // namespace

bool
computePrincipalFrame (const Eigen::MatrixXf& points, PrincipalFrame& frame, int threads)
{
  if (points.rows () == 0 || points.cols () != 3)
    return false;
  const Eigen::Index stride = (points.rows () + principal_frame_points - 1) / principal_frame_points;
  const auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
  for (Eigen::Index i = 0; i < points.rows (); i += stride)
    cloud->push_back (pcl::PointXYZ (points (i, 0), points (i, 1), points (i, 2)));
  const std::vector<double> weights = surfaceWeights (cloud, threads);

  // Accumulate in double: a cloud far from the origin would otherwise lose its shape.
  double total = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero ();
  for (std::size_t i = 0; i < cloud->size (); ++i) {
    total += weights[i];
    centroid += weights[i] * (*cloud)[i].getVector3fMap ().cast<double> ();
  }
  centroid /= total;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero ();
  for (std::size_t i = 0; i < cloud->size (); ++i) {
    const Eigen::Vector3d d = (*cloud)[i].getVector3fMap ().cast<double> () - centroid;
    covariance += weights[i] * d * d.transpose ();
  }
  covariance /= total;
  const double rms = std::sqrt (covariance.trace ());
  if (!(rms > 0.0) || !std::isfinite (rms))
    return false;

  // Eigenvalues ascending: z, x, y of the frame.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver (covariance);
  const Eigen::Vector3d x = solver.eigenvectors ().col (1).normalized ();
  const Eigen::Vector3d y = solver.eigenvectors ().col (2).normalized ();
  frame.centroid = centroid;
  frame.axes.row (0) = x.transpose ();
  frame.axes.row (1) = y.transpose ();
  frame.axes.row (2) = x.cross (y).normalized ().transpose ();
  const Eigen::Vector3d values = solver.eigenvalues ().cwiseMax (0.0);
  frame.spread = Eigen::Vector3d (std::sqrt (values[1]), std::sqrt (values[2]), std::sqrt (values[0]));
  frame.rms = rms;
  return true;
}

const std::array<Eigen::Matrix3d, 8>&
principalFrameTurns ()
{
  static const std::array<Eigen::Matrix3d, 8> turns = [] {
    std::array<Eigen::Matrix3d, 8> out;
    for (int flip = 0; flip < 2; ++flip)
      for (int quarter = 0; quarter < 4; ++quarter) {
        // Exact entries (0, +-1): a turn must not blur the coordinates it permutes.
        const Eigen::Matrix3d about_y = Eigen::AngleAxisd (quarter * EIGEN_PI / 2.0, Eigen::Vector3d::UnitY ())
                                            .toRotationMatrix ()
                                            .array ()
                                            .round ();
        const Eigen::Matrix3d about_z =
            Eigen::AngleAxisd (flip * EIGEN_PI, Eigen::Vector3d::UnitZ ()).toRotationMatrix ().array ().round ();
        out[std::size_t (flip * 4 + quarter)] = about_y * about_z;
      }
    return out;
  }();
  return turns;
}

}  // namespace symmatch
}  // namespace pcl
