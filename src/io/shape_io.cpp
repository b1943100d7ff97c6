#include "common/file_extension.h"
#include "io/shape_formats.h"
#include <pcl/symmatch/shape_io.h>

#include <utility>

namespace pcl {
namespace symmatch {

using namespace detail;

bool
loadShape (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& cloud, std::string& error)
{
  Reporter report (path, error);
  const std::string extension = lowercaseExtension (path);
  using Reader = bool (*) (Reporter&, std::string_view, Cloud&);
  const Reader read = extension == ".pcd"   ? readPcd
                      : extension == ".ply" ? readPly
                      : extension == ".obj" ? readObj
                      : extension == ".off" ? readOff
                                            : nullptr;
  if (!read)
    return report.fail ("unknown extension " + shown (extension) + " (expected .pcd, .ply, .obj or .off)");
  std::string bytes;
  if (!readNonEmptyFile (report, path, bytes))
    return false;
  Cloud points;
  if (!read (report, bytes, points))
    return false;
  if (points.empty ())
    return report.fail ("no points");
  cloud = std::move (points);
  return true;
}

bool
loadMesh (const std::string& path, pcl::PointCloud<pcl::PointXYZ>& vertices, std::vector<Eigen::Vector3i>& triangles,
          std::string& error)
{
  Reporter report (path, error);
  const std::string extension = lowercaseExtension (path);
  if (extension != ".off")
    return report.fail ("unknown extension " + shown (extension) + " for a mesh (expected .off)");
  std::string bytes;
  if (!readNonEmptyFile (report, path, bytes))
    return false;
  Cloud points;
  std::vector<Eigen::Vector3i> faces;
  if (!readOffMesh (report, bytes, points, &faces))
    return false;
  if (points.empty ())
    return report.fail ("no points");
  if (faces.empty ())
    return report.fail ("no faces");
  vertices = std::move (points);
  triangles = std::move (faces);
  return true;
}

}  // namespace symmatch
}  // namespace pcl
