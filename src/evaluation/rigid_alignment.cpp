// PCL's SVD step (in the headers below) runs Eigen's umeyama on float points, inside which
// GCC 12 reports a spurious -Warray-bounds; set before any header, since the warning is
// placed in a system header. (The test of synthetic figures avoids it in double.)
#pragma GCC diagnostic ignored "-Warray-bounds"

#include <pcl/symmatch/evaluation/impl/rigid_alignment.hpp>

#include <Eigen/Geometry>

#include <algorithm>

namespace pcl {
namespace symmatch {

#define PCL_SYMMATCH_INSTANTIATE_ALIGN(DescriptorT)                                                                    \
  template bool alignRigidly<DescriptorT> (                                                                            \
      const pcl::PointCloud<pcl::PointXYZ>::ConstPtr&, const pcl::PointCloud<pcl::PointXYZ>::ConstPtr&,                \
      const pcl::PointCloud<DescriptorT>&, const pcl::PointCloud<DescriptorT>&, double, const RigidAlignmentOptions&,   \
      RigidAlignment&, std::string&);
PCL_SYMMATCH_INSTANTIATE_ALIGN (pcl::SymmatchSignature20)
PCL_SYMMATCH_INSTANTIATE_ALIGN (pcl::FPFHSignature33)
PCL_SYMMATCH_INSTANTIATE_ALIGN (pcl::SHOT352)

Eigen::Matrix3f
poseRotation (const DatasetShape& from, const DatasetShape& to)
{
  const std::size_t rows = std::min (from.rows.size (), to.rows.size ());
  if (rows == 0)
    return Eigen::Matrix3f::Identity ();
  Eigen::Matrix3Xd a (3, Eigen::Index (rows)), b (3, Eigen::Index (rows));
  for (std::size_t r = 0; r < rows; ++r) {
    a.col (Eigen::Index (r)) = from.vertices[std::size_t (from.rows[r])].getVector3fMap ().cast<double> ();
    b.col (Eigen::Index (r)) = to.vertices[std::size_t (to.rows[r])].getVector3fMap ().cast<double> ();
  }
  const Eigen::Matrix4d motion = Eigen::umeyama (a, b, false);
  return motion.topLeftCorner<3, 3> ().cast<float> ();
}

double
rotationAngleDegrees (const Eigen::Matrix3f& a, const Eigen::Matrix3f& b)
{
  const double cosine = (double ((a * b.transpose ()).trace ()) - 1.0) / 2.0;
  return std::acos (std::max (-1.0, std::min (1.0, cosine))) * 180.0 / EIGEN_PI;
}

}  // namespace symmatch
}  // namespace pcl
