#include "common/random.h"
#include <pcl/symmatch/training/augmentation.h>

#include <pcl/common/point_tests.h>
#include <pcl/filters/farthest_point_sampling.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace pcl {
namespace symmatch {

bool
parseSubsampling (const std::string& name, Subsampling& out)
{
  if (name == "random")
    out = Subsampling::RANDOM;
  else if (name == "farthest")
    out = Subsampling::FARTHEST_POINT;
  else if (name == "surface")
    out = Subsampling::SURFACE;
  else
    return false;
  return true;
}

const char*
subsamplingName (Subsampling s)
{
  return s == Subsampling::FARTHEST_POINT ? "farthest" : s == Subsampling::SURFACE ? "surface" : "random";
}

bool
parseMirrorTruth (const std::string& name, MirrorTruth& out)
{
  if (name == "symmetry")
    out = MirrorTruth::SYMMETRY;
  else if (name == "nearest")
    out = MirrorTruth::NEAREST;
  else
    return false;
  return true;
}

const char*
mirrorTruthName (MirrorTruth t)
{
  return t == MirrorTruth::NEAREST ? "nearest" : "symmetry";
}

bool
checkAugmentation (const AugmentationOptions& options, std::string& error)
{
  if (!std::isfinite (options.noise) || options.noise < 0) {
    error = "augmentation noise must be finite and >= 0, not " + std::to_string (options.noise);
    return false;
  }
  if (!std::isfinite (options.outliers) || options.outliers < 0 || options.outliers >= 1) {
    error = "augmentation outlier fraction must be in [0, 1), not " + std::to_string (options.outliers);
    return false;
  }
  if (!std::isfinite (options.scale) || options.scale < 0) {
    error = "augmentation scale must be finite and >= 0, not " + std::to_string (options.scale);
    return false;
  }
  if (!std::isfinite (options.rotation) || options.rotation < 0) {
    error = "augmentation rotation must be finite and >= 0, not " + std::to_string (options.rotation);
    return false;
  }
  if (!(options.mirror >= 0 && options.mirror <= 1)) {
    error = "augmentation mirror probability must be in [0, 1], not " + std::to_string (options.mirror);
    return false;
  }
  if (!(options.uneven >= 0 && options.uneven <= 1)) {
    error = "uneven density probability must be in [0, 1], not " + std::to_string (options.uneven);
    return false;
  }
  if (!(options.partial >= 0 && options.partial <= 1)) {
    error = "partial cloud probability must be in [0, 1], not " + std::to_string (options.partial);
    return false;
  }
  if (options.uneven > 0 && options.subsampling != Subsampling::SURFACE) {
    error = "uneven density needs surface subsampling";
    return false;
  }
  if (options.mirror_truth == MirrorTruth::NEAREST && options.mirror == 0) {
    error = "the mirror-nearest truth is for mirrored clouds, and the mirror probability is 0";
    return false;
  }
  return true;
}

std::vector<int>
subsample (const pcl::PointCloud<pcl::PointXYZ>& cloud, int count, Subsampling method, Random& random)
{
  const int n = int (cloud.size ());
  if (count <= 0)
    return {};
  std::vector<int> indices;
  if (count >= n) {
    indices.resize (std::size_t (n));
    std::iota (indices.begin (), indices.end (), 0);
    return indices;
  }
  if (method == Subsampling::RANDOM) {
    // Not pcl::RandomSample: it draws from std::rand, the process-wide generator, so any
    // other thread calling rand (another trainer, a rank of a threaded run) changes its sample.
    indices = random.sampleWithoutReplacement (n, count);
    std::sort (indices.begin (), indices.end ());
    return indices;
  }
  // The filter only reads the cloud during this call, so it may borrow it without a copy.
  const pcl::PointCloud<pcl::PointXYZ>::ConstPtr borrowed (&cloud, [] (const pcl::PointCloud<pcl::PointXYZ>*) {});
  pcl::FarthestPointSampling<pcl::PointXYZ> filter;
  filter.setInputCloud (borrowed);
  filter.setSample (std::size_t (count));
  filter.setSeed (static_cast<unsigned int> (random.next () >> 32));
  filter.filter (indices);
  return indices;
}

namespace {

/** Bounding box and centroid of the finite points; false when there are none. */
bool
finiteExtent (const pcl::PointCloud<pcl::PointXYZ>& cloud, Eigen::Vector3f& low, Eigen::Vector3f& high,
              Eigen::Vector3d& centroid)
{
  low.setConstant (std::numeric_limits<float>::max ());
  high.setConstant (std::numeric_limits<float>::lowest ());
  centroid.setZero ();
  std::size_t finite = 0;
  for (const auto& point : cloud)
    if (pcl::isFinite (point)) {
      low = low.cwiseMin (point.getVector3fMap ());
      high = high.cwiseMax (point.getVector3fMap ());
      centroid += point.getVector3fMap ().cast<double> ();
      ++finite;
    }
  if (finite == 0)
    return false;
  centroid /= double (finite);
  return true;
}

}  // namespace

void
augment (pcl::PointCloud<pcl::PointXYZ>& cloud, const AugmentationOptions& options, Random& random)
{
  std::string error;
  if (!checkAugmentation (options, error))
    return;
  Eigen::Vector3f low, high;
  Eigen::Vector3d centroid;
  if (options.scale > 0 && finiteExtent (cloud, low, high, centroid)) {
    const double largest = std::log1p (options.scale);
    Eigen::Vector3d factor;
    for (int axis = 0; axis < 3; ++axis)
      factor[axis] = std::exp (random.uniform (-largest, largest));
    for (auto& point : cloud)
      if (pcl::isFinite (point))
        for (int axis = 0; axis < 3; ++axis)
          point.data[axis] = float (centroid[axis] + factor[axis] * (point.data[axis] - centroid[axis]));
  }
  if (options.noise > 0 && finiteExtent (cloud, low, high, centroid)) {
    const double sigma = options.noise * double (high.y () - low.y ());
    // One fixed order (point by point, x y z) keeps the stream reproducible, as addGaussianNoise.
    for (auto& point : cloud)
      if (pcl::isFinite (point)) {
        point.x = float (point.x + sigma * random.normal ());
        point.y = float (point.y + sigma * random.normal ());
        point.z = float (point.z + sigma * random.normal ());
      }
  }
  if (options.outliers > 0 && finiteExtent (cloud, low, high, centroid)) {
    const int n = int (cloud.size ());
    const int count = int (std::lround (options.outliers * n));
    for (const int i : random.sampleWithoutReplacement (n, count))
      for (int axis = 0; axis < 3; ++axis)
        cloud[i].data[axis] = float (random.uniform (low[axis], high[axis]));
  }
  if (options.rotation > 0 && finiteExtent (cloud, low, high, centroid)) {
    const double angle = random.uniform (-options.rotation, options.rotation);
    const double c = std::cos (angle), s = std::sin (angle);
    for (auto& point : cloud)
      if (pcl::isFinite (point)) {
        const double dx = point.x - centroid.x (), dz = point.z - centroid.z ();
        point.x = float (centroid.x () + c * dx + s * dz);
        point.z = float (centroid.z () - s * dx + c * dz);
      }
  }
}

}  // namespace symmatch
}  // namespace pcl
