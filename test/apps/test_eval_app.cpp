// pcl_symmatch_eval, run as a user runs it, on small datasets written by the tests (and on
// the real benchmark when ../shared/data is present).
#include <pcl/symmatch/default_model.h>

#include "support/benchmark_data.h"
#include "support/program_runner.h"
#include "support/temporary_directory.h"
#include "support/test_datasets.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <sys/wait.h>

namespace test = pcl::symmatch::test;
using pcl::symmatch::test::Cloud;
using pcl::symmatch::test::TemporaryDirectory;
using pcl::symmatch::test::Triangles;
namespace fs = std::filesystem;

namespace {

class EvalAppTest : public test::ProgramTest
{
protected:
  EvalAppTest () : ProgramTest (EVAL_APP, "test_eval_app") {}

  void
  SetUp () override
  {
    ASSERT_FALSE (root_.empty ());
    test::icosphere (2, sphere_, triangles_);
  }

  fs::path
  writePoses () const
  {
    return test::writePoses (root_, sphere_, triangles_);
  }

  fs::path
  writeRemeshed () const
  {
    return test::writeRemeshed (root_, sphere_, triangles_);
  }

  Cloud sphere_;
  Triangles triangles_;
};

std::size_t
lineCount (const fs::path& path)
{
  std::ifstream in (path);
  std::size_t lines = 0;
  for (std::string line; std::getline (in, line);)
    ++lines;
  return lines;
}

}  // namespace

TEST_F (EvalAppTest, TableCsvCurvesAndPlotForSeveralMethods)
{
  const fs::path folder = writePoses ();
  const fs::path csv = root_ / "pairs.csv", curve = root_ / "curve.csv", svg = root_ / "curve.svg";
  const std::string args = "-folder " + folder.string () + " -method trivial,learned -cache " + root_.string () +
                           " -csv " + csv.string () + " -curve " + curve.string () + " -svg " + svg.string ();
  test::RunResult result = run (args);
  ASSERT_EQ (result.status, 0) << result.errors;
  // The test shapes p8 and p9 differ by a shift: centred, the trivial map is exact.
  EXPECT_NE (result.output.find ("| poses | match | trivial | 2 | 0.00 | 0.0 | 0.00 |"), std::string::npos)
      << result.output;
  EXPECT_NE (result.output.find ("| poses | match | learned | 2 |"), std::string::npos) << result.output;
  EXPECT_NE (result.output.find ("(0 read from the cache)"), std::string::npos) << result.output;
  EXPECT_EQ (lineCount (csv), 1u + 2u * 2u);
  EXPECT_EQ (lineCount (curve), 1u + 101u);
  std::ifstream curve_in (curve);
  std::string header, first;
  std::getline (curve_in, header);
  std::getline (curve_in, first);
  EXPECT_EQ (header, "threshold,trivial,learned");
  EXPECT_EQ (first.substr (0, first.find (',', first.find (',') + 1)), "0.000000,1.000000");
  EXPECT_TRUE (fs::is_regular_file (svg));

  // Again: the geodesic distances come from the cache, the numbers stay.
  const std::string first_csv = test::readFile (csv.string ());
  result = run (args);
  ASSERT_EQ (result.status, 0) << result.errors;
  EXPECT_EQ (test::readFile (csv.string ()), first_csv);
  EXPECT_NE (result.output.find ("(2 read from the cache)"), std::string::npos) << result.output;

  // The training split, three of its 56 pairs.
  result = run ("-folder " + folder.string () + " -split train -pairs 3 -method trivial");
  ASSERT_EQ (result.status, 0) << result.errors;
  EXPECT_NE (result.output.find ("| poses train | match | trivial | 3 |"), std::string::npos) << result.output;
}

TEST_F (EvalAppTest, SymmetryAndZoomOutOnRemeshedData)
{
  const fs::path folder = writeRemeshed ();
  const test::RunResult result =
      run ("-folder " + folder.string () + " -task symmetry -method trivial -zoomout -zoomout_k0 6 -zoomout_k1 16");
  ASSERT_EQ (result.status, 0) << result.errors;
  // An ellipsoid's mirror image is itself: the trivial symmetry map is exact, before and after refinement.
  EXPECT_NE (result.output.find ("| remeshed | symmetry | trivial | 2 | 0.00 | 0.0 | 0.00 |"), std::string::npos)
      << result.output;
  EXPECT_NE (result.output.find ("| remeshed | symmetry | trivial+zo | 2 | 0.00 |"), std::string::npos)
      << result.output;

  // Matching and symmetry measure from other vertices: one cache holds both, neither evicts the other.
  const std::string cache = " -method trivial -cache " + (root_ / "cache").string () + " -folder " + folder.string ();
  ASSERT_EQ (run ("-task symmetry" + cache).status, 0);
  ASSERT_EQ (run ("-task match" + cache).status, 0);
  const test::RunResult again = run ("-task symmetry" + cache);
  ASSERT_EQ (again.status, 0) << again.errors;
  EXPECT_NE (again.output.find ("(2 read from the cache)"), std::string::npos) << again.output;
}

TEST_F (EvalAppTest, PerturbedInputsAreLabelledAndReproducible)
{
  // The label names the perturbation; the same flags give the same bytes whatever -threads.
  const fs::path csv = root_ / "moved.csv";
  const std::string args = "-folder " + writePoses ().string () +
                           " -method trivial -rotate so3 -resample 300 -density uneven -motion_seed 2 -csv " +
                           csv.string ();
  test::RunResult result = run (args + " -threads 1");
  ASSERT_EQ (result.status, 0) << result.errors;
  EXPECT_NE (result.output.find ("| poses so3 resample 300 uneven seed 2 | match | trivial | 2 |"), std::string::npos)
      << result.output;
  const std::string first = test::readFile (csv.string ());
  EXPECT_NE (first.find ("\nposes so3 resample 300 uneven seed 2,match,trivial,p8,p9,"), std::string::npos) << first;
  ASSERT_EQ (run (args + " -threads 2").status, 0);
  EXPECT_EQ (test::readFile (csv.string ()), first);

  // Symmetry of turned, resampled inputs, refined on the samples' cloud Laplacian.
  result = run ("-folder " + writeRemeshed ().string () +
                " -task symmetry -method trivial -rotate yaw -resample 200 -zoomout -zoomout_k0 6 -zoomout_k1 16");
  ASSERT_EQ (result.status, 0) << result.errors;
  EXPECT_NE (result.output.find ("| remeshed yaw resample 200 | symmetry | trivial+zo | 2 |"), std::string::npos)
      << result.output;
}

TEST_F (EvalAppTest, EachTaskDefaultsToItsOwnModel)
{
  const std::string folder = " -method learned -folder " + writeRemeshed ().string ();
  test::RunResult result = run ("-task symmetry" + folder);
  ASSERT_EQ (result.status, 0) << result.errors;
  EXPECT_NE (result.output.find ("model " + pcl::symmatch::getDefaultSymmetryModelPath () + ":"), std::string::npos)
      << result.output;
  result = run ("-task match" + folder);
  ASSERT_EQ (result.status, 0) << result.errors;
  EXPECT_NE (result.output.find ("model " + pcl::symmatch::getDefaultModelPath () + ":"), std::string::npos)
      << result.output;
}

TEST_F (EvalAppTest, BadInputGetsOneLineAndFailure)
{
  const fs::path poses = writePoses ();
  const std::string folder = " -folder " + poses.string ();
  expectFailure ("-dataset faust_r -data " + (root_ / "nothing").string (), "does not exist");
  expectFailure ("-dataset faust_x -data " + root_.string (), "unknown dataset 'faust_x'");
  expectFailure (folder + "," + writeRemeshed ().string (), "this program takes one dataset, not 2");
  expectFailure (folder + "," + poses.string (), "names " + poses.string () + " twice");
  expectFailure (folder + " -method trivial,sift", "unknown method 'sift'");
  expectFailure (folder + " -method trivial,", "comma-separated");
  expectFailure (folder + " -task pose", "-task must be match or symmetry");
  expectFailure (folder + " -task symmetry", "no symmetry ground truth");
  expectFailure (folder + " -pairs -1", "-pairs must be at least 0");
  expectFailure (folder + " -split validation", "-split must be test or train");
  expectFailure (folder + " -fpfh_radius 0", "must be positive");
  expectFailure (folder + " -dataset faust_r", "either -folder or -dataset");
  expectFailure (folder + " -method learned -model " + (poses / "off" / "p0.off").string (), "p0.off");
  expectFailure (folder + " -zoomout_basis voxels", "-zoomout_basis must be mesh or cloud");
  expectFailure (folder + " -rotate spin", "-rotate must be none, yaw or so3, not 'spin'");
  expectFailure (folder + " -resample -5", "-resample must be at least 0");
  expectFailure (folder + " -resample 5000000", "-resample must be at most 1000000");
  expectFailure (folder + " -resample 1e3", "-resample must be a whole number");
  expectFailure (folder + " -motion_seed x", "-motion_seed must be a whole number");
  expectFailure (folder + " -density uneven", "-density needs -resample N");
  expectFailure (folder + " -resample 100 -density patchy", "-density must be uniform or uneven");
  expectFailure (folder + " -resample 100 -zoomout -zoomout_basis mesh", "resampled inputs are clouds");
  expectFailure (folder + " -method trivial -partial_targets", "partial targets need partial sources");
  expectFailure (folder + " -method learned -partial cuts -max_distance -1", "-max_distance must be at least 0");
  expectFailure (folder + " -method learned -no_match -max_distance 0.3", "give it or -max_distance");
  expectFailure (folder + " -bogus 1", "unknown option");
  expectFailure (folder + " extra.off", "no file arguments");
  expectFailure (folder + " -method trivial -csv " + (root_ / "no" / "such" / "dir.csv").string (), "no folder");
  expectFailure (folder + " -method trivial -cache " + (poses / "off" / "p0.off").string (), "cache folder");
  // A corrupt shape in the folder: named in the error.
  std::ofstream (poses / "off" / "p9.off") << "OFF\n3 1 0\n0 0 0\n1 0 0\n";
  expectFailure (folder + " -method trivial", "p9.off");
}

TEST_F (EvalAppTest, WithoutDataIsAClearError)
{
  const std::string unset = "env -u SYMMATCH_DATA ";
  const int raw =
      std::system ((unset + EVAL_APP + " -method trivial > /dev/null 2> " + (root_ / "e.txt").string ()).c_str ());
  EXPECT_EQ (WEXITSTATUS (raw), 1);
  std::ifstream in (root_ / "e.txt");
  std::string line;
  std::getline (in, line);
  EXPECT_NE (line.find ("no data"), std::string::npos) << line;
}

/** \brief Runs the eval app on the real data with arguments, and returns the mean error (x100)
 * of the table's row that starts with marker, or NaN (with the app's output as a failure).
 */
double
realDataMean (const std::string& root, const std::string& arguments, const std::string& marker)
{
  TemporaryDirectory directory ("test_eval_app_real");
  const fs::path out = fs::path (directory.path ()) / "out.txt";
  const int raw = std::system (
      (std::string (EVAL_APP) + " -data " + root + " " + arguments + " > " + out.string () + " 2>&1").c_str ());
  std::ifstream in (out);
  std::stringstream text;
  text << in.rdbuf ();
  const std::size_t at = text.str ().find (marker);
  if (WEXITSTATUS (raw) != 0 || at == std::string::npos) {
    ADD_FAILURE () << arguments << ":\n" << text.str ();
    return std::numeric_limits<double>::quiet_NaN ();
  }
  return std::stod (text.str ().substr (at + marker.size ()));
}

TEST (EvalAppRealData, TrivialBaselineOnTwoFaustPairs)
{
  const std::string root = benchmarkData ();
  if (root.empty ())
    GTEST_SKIP () << "benchmark data not found (set SYMMATCH_DATA to the folder holding faust_r/)";
  // Centred nearest points land on the right body part often, but far from always.
  const double mean = realDataMean (root, "-method trivial -pairs 2", "| faust_r | match | trivial | 2 | ");
  EXPECT_GT (mean, 1.0);
  EXPECT_LT (mean, 30.0);
}

TEST (EvalAppRealData, InstalledModelsOnFaustR)
{
  const std::string root = benchmarkData ();
  if (root.empty ())
    GTEST_SKIP () << "benchmark data not found (set SYMMATCH_DATA to the folder holding faust_r/)";
  // Each task's default model, against a bar that trained models meet with room to spare
  // (doc/benchmarks.md: about 3 x100). The five symmetry shapes, 080, 084, 088, 092 and 096,
  // include an asymmetric pose and a turned body, which a model never shown mirror images
  // gets wrong: the matching model scores 11.2 there, the symmetry model 3.3.
  EXPECT_LT (realDataMean (root, "-pairs 2", "| faust_r | match | learned | 2 | "), 5.0);
  // The default model chooses each cloud's frame: turned in 3-D, its maps are as good.
  EXPECT_LT (realDataMean (root, "-pairs 2 -rotate so3", "| faust_r so3 | match | learned | 2 | "), 5.0);
  EXPECT_LT (realDataMean (root, "-task symmetry -pairs 5", "| faust_r | symmetry | learned | 5 | "), 5.0);
  EXPECT_LT (realDataMean (root, "-task symmetry -pairs 5 -rotate so3", "| faust_r so3 | symmetry | learned | 5 | "),
             5.0);
}
