// Fuzz target: a dataset's ground-truth rows (corres/<shape>.vts, read as loadDatasetShape
// reads them, with loadIndexMap, the reader of the programs' -truth maps too), for a fixed
// small mesh.
#include <pcl/symmatch/data/dataset.h>

#include "fuzz_input.h"

#include <filesystem>
#include <fstream>
#include <string>

using namespace pcl::symmatch;

namespace {

constexpr int kVertices = 6;

/** \brief A dataset folder of one octahedron whose .vts file is the fuzzer's. */
DatasetDescription
makeDataset ()
{
  DatasetDescription d;
  d.name = "fuzz";
  d.folder = fuzz::scratchPath ("dataset");
  std::filesystem::create_directories (d.folder + "/off");
  std::filesystem::create_directories (d.folder + "/corres");
  std::ofstream off (d.folder + "/off/shape.off");
  off << "OFF\n6 8 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 0 1\n0 0 -1\n"
         "3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";
  d.shapes = {"shape"};
  d.train = {0};
  d.same_vertex_order = false;
  d.row_count = 4;
  return d;
}

}  // namespace

extern "C" int
LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
  static const DatasetDescription dataset = makeDataset ();
  fuzz::writeFile (dataset.folder + "/corres/shape.vts", data, size);
  DatasetShape shape;
  std::string error;
  if (!loadDatasetShape (dataset, 0, shape, error)) {
    fuzz::checkReason (error);
    if (!shape.rows.empty () || !shape.vertices.empty ())
      fuzz::violated ("a failed read leaves the shape unchanged");
    return 0;
  }
  if (shape.rows.size () != dataset.row_count || shape.vertices.size () != std::size_t (kVertices))
    fuzz::violated ("a shape that loads has the dataset's row count");
  for (int row : shape.rows)
    if (row < 0 || row >= kVertices)
      fuzz::violated ("every row names a vertex of the mesh", std::to_string (row));
  return 0;
}
