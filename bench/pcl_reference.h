#pragma once
// What a plain PCL program does to match two clouds, shared by bench_pcl and
// bench_fpfh_match: normals and FPFH with PCL's OMP estimators, radii of 5 % of the
// bounding-box diagonal, then each source point's nearest target FPFH by a kd-tree.

#include <pcl/common/common.h>
#include <pcl/correspondence.h>
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/registration/correspondence_estimation.h>

namespace pcl {
namespace symmatch {
namespace bench {

/** \brief The radius PCL's descriptors get here: 5 % of the cloud's bounding-box diagonal. */
inline float
radius (const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  pcl::PointXYZ low, high;
  pcl::getMinMax3D (cloud, low, high);
  return 0.05f * (high.getVector3fMap () - low.getVector3fMap ()).norm ();
}

/** \brief Normals of a cloud on threads threads (0: all cores). */
inline pcl::PointCloud<pcl::Normal>::Ptr
normals (const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, unsigned threads)
{
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> estimation (threads);
  estimation.setInputCloud (cloud);
  estimation.setRadiusSearch (radius (*cloud));
  const auto out = std::make_shared<pcl::PointCloud<pcl::Normal>> ();
  estimation.compute (*out);
  return out;
}

/** \brief Normals and FPFH of a cloud, as a PCL program computes them (threads 0: all cores). */
inline pcl::PointCloud<pcl::FPFHSignature33>::Ptr
normalsAndFPFH (const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud, unsigned threads)
{
  pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fpfh (threads);
  fpfh.setInputCloud (cloud);
  fpfh.setInputNormals (normals (cloud, threads));
  fpfh.setRadiusSearch (radius (*cloud));
  const auto out = std::make_shared<pcl::PointCloud<pcl::FPFHSignature33>> ();
  fpfh.compute (*out);
  return out;
}

/** \brief Each source descriptor's nearest target descriptor, by PCL's kd-tree. */
inline pcl::Correspondences
matchFPFH (const pcl::PointCloud<pcl::FPFHSignature33>::Ptr& source,
           const pcl::PointCloud<pcl::FPFHSignature33>::Ptr& target)
{
  pcl::registration::CorrespondenceEstimation<pcl::FPFHSignature33, pcl::FPFHSignature33> search;
  search.setInputSource (source);
  search.setInputTarget (target);
  pcl::Correspondences correspondences;
  search.determineCorrespondences (correspondences);
  return correspondences;
}

}  // namespace bench
}  // namespace symmatch
}  // namespace pcl
