#pragma once
// Small datasets in the benchmark layout (doc/evaluation.md), written by the tests of the
// programs that read them.

#include "support/test_meshes.h"

#include <filesystem>
#include <fstream>
#include <string>

namespace pcl {
namespace symmatch {
namespace test {

/** \brief An icosphere stretched to the ellipsoid (a, b, c) and shifted along z, as an OFF
 * file: mirror-symmetric in x.
 */
inline void
writeEllipsoid (const std::filesystem::path& path, const Cloud& sphere, const Triangles& triangles, float a, float b,
                float c, float shift)
{
  std::filesystem::create_directories (path.parent_path ());
  std::ofstream out (path);
  out << "OFF\n" << sphere.size () << " " << triangles.size () << " 0\n";
  for (const pcl::PointXYZ& p : sphere)
    out << a * p.x << " " << b * p.y << " " << c * p.z + shift << "\n";
  for (const Eigen::Vector3i& t : triangles)
    out << "3 " << t[0] << " " << t[1] << " " << t[2] << "\n";
}

/** \brief root/poses: ten ellipsoids in one vertex order (ground truth: identity); the two
 * test shapes differ by a shift only.
 */
inline std::filesystem::path
writePoses (const std::filesystem::path& root, const Cloud& sphere, const Triangles& triangles)
{
  const std::filesystem::path folder = root / "poses";
  for (int s = 0; s < 10; ++s)
    writeEllipsoid (folder / "off" / ("p" + std::to_string (s) + ".off"), sphere, triangles,
                    0.6f + 0.02f * float (std::min (s, 8)), 1.0f, 0.4f, s == 9 ? 0.5f : 0.0f);
  return folder;
}

/** \brief root/remeshed: ten ellipsoids as remeshed data, rows in corres/ for the vertices
 * with x > 0 only and their x mirrors as symmetry, so that matching and symmetry measure
 * from other vertices; coordinates times scale, as data in another unit. With every_vertex,
 * root/remeshed_all: a row for every vertex, so that every point of the surface is near one.
 */
inline std::filesystem::path
writeRemeshed (const std::filesystem::path& root, const Cloud& sphere, const Triangles& triangles, float scale = 1.0f,
               bool every_vertex = false)
{
  const std::filesystem::path folder = root / (every_vertex ? "remeshed_all" : "remeshed");
  std::string rows, symmetry;
  for (std::size_t i = 0; i < sphere.size (); ++i) {
    if (!every_vertex && !(sphere[i].x > 1e-4f))
      continue;
    std::size_t mirror = 0;
    float best = 1e9f;
    for (std::size_t j = 0; j < sphere.size (); ++j) {
      const float d = Eigen::Vector3f (sphere[i].x + sphere[j].x, sphere[i].y - sphere[j].y, sphere[i].z - sphere[j].z)
                          .squaredNorm ();
      if (d < best) {
        best = d;
        mirror = j;
      }
    }
    rows += std::to_string (i + 1) + "\n";
    symmetry += std::to_string (mirror + 1) + "\n";
  }
  std::filesystem::create_directories (folder / "corres");
  for (int s = 0; s < 10; ++s) {
    const std::string name = "r" + std::to_string (s);
    writeEllipsoid (folder / "off" / (name + ".off"), sphere, triangles, scale * (0.6f + 0.02f * float (s)), scale,
                    scale * 0.4f, 0.0f);
    std::ofstream (folder / "corres" / (name + ".vts")) << rows;
    std::ofstream (folder / "corres" / (name + ".sym.vts")) << symmetry;
  }
  return folder;
}

}  // namespace test
}  // namespace symmatch
}  // namespace pcl
