// Fuzz target: the shape readers (loadShape, and loadMesh for OFF) on the bytes of a file
// whose extension SHAPE_EXTENSION chooses the format.
#include <pcl/symmatch/shape_io.h>

#include "fuzz_input.h"

#include <cmath>
#include <string>
#include <vector>

using namespace pcl::symmatch;

namespace {

void
checkCloud (const pcl::PointCloud<pcl::PointXYZ>& cloud)
{
  if (cloud.empty () || cloud.size () != std::size_t (cloud.width) * cloud.height)
    fuzz::violated ("a cloud that loads is non-empty and consistent");
  for (const pcl::PointXYZ& p : cloud)
    if (!std::isfinite (p.x) || !std::isfinite (p.y) || !std::isfinite (p.z))
      fuzz::violated ("every coordinate read is finite");
}

}  // namespace

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
  static const std::string path = fuzz::scratchPath (std::string ("shape") + SHAPE_EXTENSION);
  fuzz::writeFile (path, data, size);

  pcl::PointCloud<pcl::PointXYZ> cloud;
  cloud.push_back (pcl::PointXYZ (1, 2, 3));  // what a failed read must leave alone
  std::string error;
  if (loadShape (path, cloud, error))
    checkCloud (cloud);
  else {
    fuzz::checkReason (error);
    if (cloud.size () != 1 || cloud[0].x != 1)
      fuzz::violated ("a failed read leaves the cloud unchanged");
  }

  if (std::string (SHAPE_EXTENSION) == ".off") {
    pcl::PointCloud<pcl::PointXYZ> vertices;
    std::vector<Eigen::Vector3i> triangles;
    if (loadMesh (path, vertices, triangles, error)) {
      checkCloud (vertices);
      if (triangles.empty ())
        fuzz::violated ("a mesh that loads has faces");
      const int n = int (vertices.size ());
      for (const Eigen::Vector3i& t : triangles)
        if (t.minCoeff () < 0 || t.maxCoeff () >= n || t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
          fuzz::violated ("triangles name three distinct vertices of the mesh");
    }
    else {
      fuzz::checkReason (error);
      if (!vertices.empty () || !triangles.empty ())
        fuzz::violated ("a failed mesh read leaves its outputs unchanged");
    }
  }
  return 0;
}
