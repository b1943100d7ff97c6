// A plain PCL program, the reference of bench/compare_match.sh: reads two clouds (.pcd or
// .ply), computes normals and FPFH of both with PCL's OMP estimators on all cores, and
// matches each source point to its nearest target FPFH with a kd-tree, as a PCL user's
// program does, as bench_pcl's BM_MatchFPFHFromFiles does it (pcl_reference.h).
#include "pcl_reference.h"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <cstdio>
#include <string>

namespace {

bool
readCloud (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  const bool ply = path.size () > 4 && path.compare (path.size () - 4, 4, ".ply") == 0;
  return (ply ? pcl::io::loadPLYFile (path, cloud) : pcl::io::loadPCDFile (path, cloud)) == 0 && !cloud.empty ();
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
    descriptors[c] = pcl::symmatch::bench::normalsAndFPFH (cloud, 0);
  }
  const pcl::Correspondences correspondences = pcl::symmatch::bench::matchFPFH (descriptors[0], descriptors[1]);
  std::printf ("%zu correspondences\n", correspondences.size ());
  return 0;
}
