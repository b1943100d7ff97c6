// Writes the seed corpus of every fuzz target into FOLDER/<target>/: small valid inputs of
// each format, made by this module's writers, by PCL's writers (the reference for PCD and
// PLY) or by hand, so that the fuzzers start from every variant the readers accept.
#include <pcl/symmatch/model_file.h>

#include "small_run.h"

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

using namespace pcl::symmatch;
namespace fs = std::filesystem;

namespace {

void
write (const fs::path& path, const std::string& bytes)
{
  fs::create_directories (path.parent_path ());
  std::ofstream (path, std::ios::binary) << bytes;
}

std::string
read (const fs::path& path)
{
  std::ifstream in (path, std::ios::binary);
  return std::string ((std::istreambuf_iterator<char> (in)), std::istreambuf_iterator<char> ());
}

pcl::PointCloud<pcl::PointXYZ>
tetrahedron ()
{
  pcl::PointCloud<pcl::PointXYZ> cloud;
  for (const auto& p : {pcl::PointXYZ (0, 0, 0), pcl::PointXYZ (1, 0, 0), pcl::PointXYZ (0, 1, 0),
                        pcl::PointXYZ (0, 0, 1.5f)})
    cloud.push_back (p);
  return cloud;
}

void
models (const fs::path& folder)
{
  PointNetConfig small;
  small.point_widths = {4, 8};
  small.global_widths = {8};
  small.head_widths = {8};
  small.embedding_size = 3;
  PointNetConfig no_global = small;
  no_global.global_widths.clear ();
  InputNormalization unit;
  unit.target_rms = 0.5f;
  int index = 0;
  for (const PointNetConfig& config : {small, no_global}) {
    EmbeddingModel model (config, unit);
    model.getNetwork ().initialize (std::uint64_t (index + 1));
    write (folder / ("model" + std::to_string (index++)), serializeModel (model));
  }
}

void
checkpoints (const fs::path& folder)
{
  const std::vector<TrainingShape> shapes = fuzz::smallRunShapes ();
  const std::unique_ptr<Trainer> trainer = fuzz::smallRun (shapes);
  write (folder / "fresh", trainer->serializeState ());
  LossValues values;
  std::string error;
  trainer->step (values, error);
  trainer->recordValidation (0.25);
  write (folder / "stepped", trainer->serializeState ());
}

void
pcdFiles (const fs::path& folder)
{
  const pcl::PointCloud<pcl::PointXYZ> cloud = tetrahedron ();
  fs::create_directories (folder);
  const fs::path scratch = folder / "scratch.pcd";
  pcl::PCDWriter writer;
  const std::pair<const char*, int> kinds[] = {{"ascii", 0}, {"binary", 1}, {"binary_compressed", 2}};
  for (const auto& [name, kind] : kinds) {
    if (kind == 0)
      writer.writeASCII (scratch.string (), cloud);
    else if (kind == 1)
      writer.writeBinary (scratch.string (), cloud);
    else
      writer.writeBinaryCompressed (scratch.string (), cloud);
    write (folder / name, read (scratch));
  }
  fs::remove (scratch);
  write (folder / "double_and_extra_field",
         "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 8 8 8 4\nTYPE F F F U\nCOUNT 1 1 1 1\n"
         "WIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n0.5 1 2 7\n-1 +2e-3 3 8\n");
}

void
plyFiles (const fs::path& folder)
{
  const pcl::PointCloud<pcl::PointXYZ> cloud = tetrahedron ();
  fs::create_directories (folder);
  const fs::path scratch = folder / "scratch.ply";
  pcl::PLYWriter writer;
  writer.write (scratch.string (), cloud, false);
  write (folder / "ascii", read (scratch));
  writer.write (scratch.string (), cloud, true);
  write (folder / "binary_little_endian", read (scratch));
  fs::remove (scratch);
  std::string big = "ply\nformat binary_big_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                    "property float z\nend_header\n";
  const unsigned char coordinates[24] = {0x3f, 0x80, 0, 0, 0x40, 0, 0, 0, 0x40, 0x40, 0, 0,
                                         0xbf, 0x80, 0, 0, 0,    0, 0, 0, 0x3f, 0,    0, 0};
  big.append (reinterpret_cast<const char*> (coordinates), sizeof coordinates);
  write (folder / "binary_big_endian", big);
  write (folder / "mesh_with_colours",
         "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 3\nproperty double x\nproperty double y\n"
         "property double z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n"
         "3 0 1 2\n");
}

}  // namespace

int
main (int argc, char** argv)
{
  if (argc != 2) {
    std::fprintf (stderr, "usage: %s FOLDER (writes FOLDER/<fuzz target>/...)\n", argv[0]);
    return 1;
  }
  const fs::path root = argv[1];
  models (root / "model_file");
  checkpoints (root / "checkpoint");
  pcdFiles (root / "shape_pcd");
  plyFiles (root / "shape_ply");
  write (root / "shape_obj" / "mesh", "# a triangle\nv 0 0 0\nv 1 0 0\nv 0 1 0 1.0\nvn 0 0 1\nf 1//1 2//1 3//1\n");
  write (root / "shape_obj" / "points", "v 1.5 -2 3e1\r\nv 0 0 0\r\n");
  write (root / "shape_off" / "triangles", "OFF\n4 4 6\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  write (root / "shape_off" / "quad_and_comments",
         "OFF # a square\n\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3 255 0 0\n");
  write (root / "vts" / "rows", "1\n2\n3\n6\n");
  write (root / "vts" / "crlf_and_spaces", " 6\r\n\t5 \r\n4\r\n1");
  std::printf ("seed corpus written to %s\n", root.string ().c_str ());
  return 0;
}
