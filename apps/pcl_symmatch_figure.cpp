// Writes a synthetic articulated figure in a pose: example input whose ground truth is known.
// Two figures written with the same -seed and -points correspond point for point.
#include "support/options.h"
#include "support/outputs.h"

#include <pcl/symmatch/data/synthetic_figure.h>
#include <pcl/symmatch/shape_io.h>

#include <pcl/console/parse.h>
#include <pcl/console/print.h>

#include <string>
#include <vector>

using namespace pcl::console;
using namespace pcl::symmatch;

namespace {

void
printUsage (const char* program)
{
  print_info ("Usage: %s [options] <output.ply>\n"
              "Writes a synthetic figure (torso, head, arms, legs; y up, x left/right) as a PLY cloud\n"
              "coloured by body part. Figures with the same -seed and -points correspond point for point.\n"
              "  -points N       number of points (default 3000)\n"
              "  -seed N         the figure's sampling (default 1)\n"
              "  -pose N         a random pose from this seed; 0 is the rest pose (default 0)\n"
              "  -max_angle F    largest joint angle change from rest, radians (default 0.9)\n"
              "  -symmetry FILE  also write the ground-truth symmetry: one line per point, its mirror point\n"
              "  -h              this help\n",
              program);
}

}  // namespace

int
main (int argc, char** argv)
{
  std::vector<std::string> files;
  const int status = program::parseArguments (argc, argv, {"-points", "-seed", "-pose", "-max_angle", "-symmetry"}, {},
                                              1, "one output file", printUsage, files);
  if (status >= 0)
    return status;
  std::string error;
  int points = 3000, seed = 1, pose_seed = 0;
  float max_angle = 0.9f;
  std::string symmetry_path;
  parse_argument (argc, argv, "-symmetry", symmetry_path);
  if (!program::readOption (argc, argv, "-points", 1, points) || !program::readOption (argc, argv, "-seed", 0, seed) ||
      !program::readOption (argc, argv, "-pose", 0, pose_seed) ||
      !program::readOption (argc, argv, "-max_angle", 0.0f, max_angle))
    return 1;
  if (points > 10000000) {
    print_error ("-points must be at most 10^7, not %d\n", points);
    return 1;
  }
  if (!program::checkOutputFolder (files[0]) || !program::checkOutputFolder (symmetry_path))
    return 1;
  const SyntheticFigure figure{FigureProportions (), std::size_t (points), std::uint64_t (seed)};
  const FigurePose pose =
      pose_seed == 0 ? FigurePose () : FigurePose::randomPose (std::uint64_t (pose_seed), max_angle);
  pcl::PointCloud<pcl::PointXYZ> xyz;
  figure.computeCloud (pose, xyz);
  // Body parts in distinct colours; left and right of a limb alike, so the picture shows
  // the symmetry too.
  static const std::uint8_t palette[][3] = {{200, 200, 200}, {240, 200, 160}, {220, 60, 60},  {240, 150, 40},
                                            {220, 60, 60},   {240, 150, 40},  {60, 120, 220}, {60, 200, 120},
                                            {60, 120, 220},  {60, 200, 120}};
  pcl::PointCloud<pcl::PointXYZRGB> cloud;
  cloud.resize (xyz.size ());
  for (std::size_t i = 0; i < xyz.size (); ++i) {
    cloud[i].getVector3fMap () = xyz[i].getVector3fMap ();
    const auto* rgb = palette[std::size_t (figure.getPartLabels ()[i])];
    cloud[i].r = rgb[0];
    cloud[i].g = rgb[1];
    cloud[i].b = rgb[2];
  }
  if (!saveColoredPly (files[0], cloud, error) ||
      (!symmetry_path.empty () && !saveIndexMap (symmetry_path, figure.getSymmetry (), error))) {
    print_error ("%s\n", error.c_str ());
    return 1;
  }
  print_info ("wrote %zu points to %s%s%s\n", cloud.size (), files[0].c_str (),
              symmetry_path.empty () ? "" : " and the symmetry to ", symmetry_path.c_str ());
  return 0;
}
