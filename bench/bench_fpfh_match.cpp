// A plain PCL program, the reference of bench/compare_match.sh: reads two clouds (.pcd or
// .ply), computes normals and FPFH of both with PCL's OMP estimators on all cores, and
// matches each source point to its nearest target FPFH with a kd-tree, as a PCL user's
// program does. Radii: 5 % of each cloud's bounding-box diagonal, as in bench_pcl.
#include <pcl/common/common.h>
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>
#include <pcl/registration/correspondence_estimation.h>

#include <cstdio>
#include <string>

namespace {

bool
readCloud (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  const bool ply = path.size () > 4 && path.compare (path.size () - 4, 4, ".ply") == 0;
  return (ply ? pcl::io::loadPLYFile (path, cloud) : pcl::io::loadPCDFile (path, cloud)) == 0 && !cloud.empty ();
}

pcl::PointCloud<pcl::FPFHSignature33>::Ptr
normalsAndFPFH (const pcl::PointCloud<pcl::PointXYZ>::Ptr& cloud)
{
  pcl::PointXYZ low, high;
  pcl::getMinMax3D (*cloud, low, high);
  const double radius = 0.05 * (high.getVector3fMap () - low.getVector3fMap ()).norm ();
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> normal_estimation;
  normal_estimation.setInputCloud (cloud);
  normal_estimation.setRadiusSearch (radius);
  const auto normals = std::make_shared<pcl::PointCloud<pcl::Normal>> ();
  normal_estimation.compute (*normals);
  pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fpfh;
  fpfh.setInputCloud (cloud);
  fpfh.setInputNormals (normals);
  fpfh.setRadiusSearch (radius);
  const auto descriptors = std::make_shared<pcl::PointCloud<pcl::FPFHSignature33>> ();
  fpfh.compute (*descriptors);
  return descriptors;
}

}  // namespace

int
main (int argc, char** argv)
{
  if (argc != 3) {
    std::fprintf (stderr, "usage: %s <source.pcd|.ply> <target.pcd|.ply>\n", argv[0]);
    return 1;
  }
  pcl::PointCloud<pcl::FPFHSignature33>::Ptr descriptors[2];
  for (int c = 0; c < 2; ++c) {
    const auto cloud = std::make_shared<pcl::PointCloud<pcl::PointXYZ>> ();
    if (!readCloud (argv[c + 1], *cloud)) {
      std::fprintf (stderr, "error: cannot read a cloud from '%s'\n", argv[c + 1]);
      return 1;
    }
    descriptors[c] = normalsAndFPFH (cloud);
  }
  pcl::registration::CorrespondenceEstimation<pcl::FPFHSignature33, pcl::FPFHSignature33> search;
  search.setInputSource (descriptors[0]);
  search.setInputTarget (descriptors[1]);
  pcl::Correspondences correspondences;
  search.determineCorrespondences (correspondences);
  std::printf ("%zu correspondences\n", correspondences.size ());
  return 0;
}
