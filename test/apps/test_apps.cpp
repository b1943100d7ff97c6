// The command-line programs, run as a user runs them.
#include <pcl/symmatch/default_model.h>
#include <pcl/symmatch/model_file.h>
#include <pcl/symmatch/shape_io.h>

#include "support/program_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numeric>

using namespace pcl::symmatch;
using pcl::symmatch::test::TemporaryDirectory;

namespace {

class AppsTest : public ::testing::Test
{
protected:
  void
  SetUp () override
  {
    dir_ = directory_.path ();
    ASSERT_FALSE (dir_.empty ());
    ASSERT_EQ (run (FIGURE_APP, "-points 800 -pose 3 -symmetry " + path ("a.sym") + " " + path ("a.ply")).status, 0);
    ASSERT_EQ (run (FIGURE_APP, "-points 800 -pose 4 " + path ("b.ply")).status, 0);
  }

  std::string
  path (const std::string& name) const
  {
    return dir_ + "/" + name;
  }

  test::RunResult
  run (const std::string& program, const std::string& args) const
  {
    return test::runProgram (program, args, dir_);
  }

  void
  expectFailure (const std::string& program, const std::string& args, const std::string& reason) const
  {
    test::expectOneLineFailure (run (program, args), reason, args);
  }

  TemporaryDirectory directory_{"test_apps"};
  std::string dir_;
  const std::string synthetic_model_ = std::string ("-model ") + SYNTHETIC_MODEL + " ";
};

std::vector<int>
readMap (const std::string& path)
{
  std::vector<int> map;
  std::string error;
  EXPECT_TRUE (loadIndexMap (path, map, error)) << error;
  return map;
}

}  // namespace

TEST_F (AppsTest, MatchWritesMapAndPicture)
{
  ASSERT_FALSE (getDefaultModelPath ().empty ());
  const test::RunResult result = run (MATCH_APP, synthetic_model_ + "-map " + path ("ab.map") + " -colored " +
                                                     path ("ab.ply") + " " + path ("a.ply") + " " + path ("b.ply"));
  ASSERT_EQ (result.status, 0) << result.errors;
  const std::vector<int> map = readMap (path ("ab.map"));
  ASSERT_EQ (map.size (), 800u);
  pcl::PointCloud<pcl::PointXYZ> target, picture;
  std::string error;
  ASSERT_TRUE (loadShape (path ("b.ply"), target, error));
  ASSERT_TRUE (loadShape (path ("ab.ply"), picture, error));
  EXPECT_EQ (picture.size (), 1600u);
  // The synthetic model knows these figures: matches land near the true point (the identity).
  double total = 0;
  for (int i = 0; i < 800; ++i) {
    ASSERT_GE (map[i], 0);
    total += (target[map[i]].getVector3fMap () - target[i].getVector3fMap ()).norm ();
  }
  EXPECT_LT (total / 800, 0.1) << "mean distance to the true match, in figure heights";
}

TEST_F (AppsTest, UnmatchedPointsAreMinusOneInTheMap)
{
  // Mutual matches only: the points left out are written as -1 (the map's "no match"), and a
  // truth that gives some points no partner is measured on the others.
  std::vector<int> truth (800);
  std::iota (truth.begin (), truth.end (), 0);
  std::fill (truth.begin (), truth.begin () + 100, -1);
  std::string error;
  ASSERT_TRUE (saveIndexMap (path ("truth.map"), truth, error)) << error;
  const test::RunResult result =
      run (MATCH_APP, synthetic_model_ + "-reciprocal -truth " + path ("truth.map") + " -map " + path ("ab.map") + " " +
                          path ("a.ply") + " " + path ("b.ply"));
  ASSERT_EQ (result.status, 0) << result.errors;
  const std::vector<int> map = readMap (path ("ab.map"));
  ASSERT_EQ (map.size (), 800u);
  const std::size_t unmatched = std::size_t (std::count (map.begin (), map.end (), -1));
  EXPECT_GT (unmatched, 0u);
  EXPECT_LT (unmatched, 800u);
  for (int j : map)
    ASSERT_TRUE (j == -1 || (j >= 0 && j < 800)) << j;
  EXPECT_NE (result.output.find ("matches kept: " + std::to_string (800 - unmatched)), std::string::npos)
      << result.output;
}

TEST_F (AppsTest, FarPartnersAnswerNoMatch)
{
  // A largest descriptor distance of 0 leaves every point of the mirror image too far: the
  // symmetry map is all -1. -no_match takes the documented threshold.
  const test::RunResult none =
      run (SYMMETRY_APP, synthetic_model_ + "-max_distance 0 -map " + path ("none.map") + " " + path ("a.ply"));
  ASSERT_EQ (none.status, 0) << none.errors;
  const std::vector<int> map = readMap (path ("none.map"));
  ASSERT_EQ (map.size (), 800u);
  EXPECT_EQ (std::count (map.begin (), map.end (), -1), 800);
  const test::RunResult kept = run (MATCH_APP, synthetic_model_ + "-no_match -map " + path ("nm.map") + " " +
                                                   path ("a.ply") + " " + path ("b.ply"));
  ASSERT_EQ (kept.status, 0) << kept.errors;
  for (int j : readMap (path ("nm.map")))
    ASSERT_TRUE (j == -1 || (j >= 0 && j < 800)) << j;
}

TEST_F (AppsTest, SymmetryWritesMapAndPicture)
{
  const test::RunResult result = run (SYMMETRY_APP, synthetic_model_ + "-map " + path ("a.map") + " -colored " +
                                                        path ("a_sym.ply") + " " + path ("a.ply"));
  ASSERT_EQ (result.status, 0) << result.errors;
  const std::vector<int> map = readMap (path ("a.map")), truth = readMap (path ("a.sym"));
  ASSERT_EQ (map.size (), 800u);
  pcl::PointCloud<pcl::PointXYZ> cloud;
  std::string error;
  ASSERT_TRUE (loadShape (path ("a.ply"), cloud, error));
  double total = 0;
  for (int i = 0; i < 800; ++i)
    total += (cloud[map[i]].getVector3fMap () - cloud[truth[i]].getVector3fMap ()).norm ();
  EXPECT_LT (total / 800, 0.1) << "mean distance to the true mirror point, in figure heights";
  EXPECT_EQ (run (SYMMETRY_APP, "-axis y " + path ("a.ply")).status, 0);
  EXPECT_EQ (run (SYMMETRY_APP, "-truth " + path ("a.sym") + " " + path ("a.ply")).status, 0);
}

TEST_F (AppsTest, SymmetryAndMatchDefaultToTheirOwnModels)
{
  const std::string match_model = getDefaultModelPath (), symmetry_model = getDefaultSymmetryModelPath ();
  // Two settings (SYMMATCH_DEFAULT_MODEL, SYMMATCH_SYMMETRY_MODEL), which may name one model.
  ASSERT_FALSE (symmetry_model.empty ());
  ASSERT_FALSE (match_model.empty ());
  test::RunResult result = run (SYMMETRY_APP, path ("a.ply"));
  ASSERT_EQ (result.status, 0) << result.errors;
  EXPECT_NE (result.output.find ("model " + symmetry_model + ":"), std::string::npos) << result.output;
  result = run (MATCH_APP, path ("a.ply") + " " + path ("b.ply"));
  ASSERT_EQ (result.status, 0) << result.errors;
  EXPECT_NE (result.output.find ("model " + match_model + ":"), std::string::npos) << result.output;
}

TEST_F (AppsTest, ZoomOutRefinesMatchAndSymmetry)
{
  pcl::PointCloud<pcl::PointXYZ> a, b;
  std::string error;
  ASSERT_TRUE (loadShape (path ("a.ply"), a, error));
  ASSERT_TRUE (loadShape (path ("b.ply"), b, error));
  std::ofstream identity (path ("ab.truth"));
  for (int i = 0; i < 800; ++i)
    identity << i << "\n";
  identity.close ();
  // The mean distance to the true match (the identity) or mirror point, in figure heights.
  auto mean = [] (const pcl::PointCloud<pcl::PointXYZ>& cloud, const std::vector<int>& map,
                  const std::vector<int>& truth) {
    double total = 0;
    for (std::size_t i = 0; i < map.size (); ++i)
      total += (cloud[map[i]].getVector3fMap () - cloud[truth[i]].getVector3fMap ()).norm ();
    return total / static_cast<double> (map.size ());
  };
  std::vector<int> truth (800);
  std::iota (truth.begin (), truth.end (), 0);

  test::RunResult result =
      run (MATCH_APP, synthetic_model_ + "-map " + path ("plain.map") + " " + path ("a.ply") + " " + path ("b.ply"));
  ASSERT_EQ (result.status, 0) << result.errors;
  result = run (MATCH_APP, synthetic_model_ + "-zoomout -truth " + path ("ab.truth") + " -map " + path ("zo.map") +
                               " " + path ("a.ply") + " " + path ("b.ply"));
  ASSERT_EQ (result.status, 0) << result.errors;
  EXPECT_EQ (result.output.find ("rectangular"), std::string::npos) << result.output;
  const std::vector<int> refined = readMap (path ("zo.map"));
  ASSERT_EQ (refined.size (), 800u);
  const double plain_error = mean (b, readMap (path ("plain.map")), truth), refined_error = mean (b, refined, truth);
  // Measured: 0.019 -> 0.0058 (1.5 % -> 0.45 % of the diagonal); symmetry (k 10-60) 0.022 -> 0.0081.
  EXPECT_LT (refined_error, 0.7 * plain_error);

  // Two whole figures: -zoomout_partial fits rectangular maps, sized by the bases'
  // eigenvalues, and -zoomout_both_ways refines the map with its inverse; both still refine.
  for (const auto& [flag, said] :
       {std::make_pair ("-zoomout_partial", "rectangular maps"), std::make_pair ("-zoomout_both_ways", "both ways")}) {
    SCOPED_TRACE (flag);
    const std::string map_path = path (std::string ("zo") + flag + ".map");
    result = run (MATCH_APP, synthetic_model_ + "-zoomout " + flag + " -map " + map_path + " " + path ("a.ply") + " " +
                                 path ("b.ply"));
    ASSERT_EQ (result.status, 0) << result.errors;
    EXPECT_NE (result.output.find (said), std::string::npos) << result.output;
    const std::vector<int> refined_variant = readMap (map_path);
    ASSERT_EQ (refined_variant.size (), 800u);
    EXPECT_LT (mean (b, refined_variant, truth), 0.7 * plain_error);
  }

  const std::vector<int> mirror = readMap (path ("a.sym"));
  result = run (SYMMETRY_APP, synthetic_model_ + "-map " + path ("plain.sym") + " " + path ("a.ply"));
  ASSERT_EQ (result.status, 0) << result.errors;
  result = run (SYMMETRY_APP, synthetic_model_ + "-zoomout -zoomout_k0 10 -zoomout_k1 60 -zoomout_step 10 -truth " +
                                  path ("a.sym") + " -map " + path ("zo.sym") + " " + path ("a.ply"));
  ASSERT_EQ (result.status, 0) << result.errors;
  const double plain_symmetry = mean (a, readMap (path ("plain.sym")), mirror);
  const double refined_symmetry = mean (a, readMap (path ("zo.sym")), mirror);
  std::cout << "figures of 800 points, mean error without and with ZoomOut: match " << plain_error << " -> "
            << refined_error << ", symmetry " << plain_symmetry << " -> " << refined_symmetry << "\n";
  EXPECT_LT (refined_symmetry, 0.7 * plain_symmetry);
}

TEST_F (AppsTest, HelpExitsCleanly)
{
  for (const char* app : {MATCH_APP, SYMMETRY_APP, FIGURE_APP})
    EXPECT_EQ (run (app, "-h").status, 0) << app;
}

TEST_F (AppsTest, BadInputGivesOneLineAndNonZeroExit)
{
  const std::string a = path ("a.ply"), b = path ("b.ply");
  std::ofstream (path ("empty.ply")).close ();
  std::ofstream (path ("junk.pcd")) << "\x7f\x01binary junk\x02\x03";
  std::ofstream (path ("cloud.xyz")) << "1 2 3\n";
  // A model of the wrong kind: 8-dimensional descriptors where the programs use 20.
  EmbeddingModel small (PointNetConfig{{8}, {}, {8}, 8});
  std::string error;
  ASSERT_TRUE (saveModel (small, path ("k8.model"), error)) << error;

  expectFailure (MATCH_APP, a + " " + path ("missing.ply"), "missing.ply");
  expectFailure (MATCH_APP, a + " " + path ("empty.ply"), "empty.ply");
  expectFailure (MATCH_APP, path ("junk.pcd") + " " + b, "junk.pcd");
  expectFailure (MATCH_APP, path ("cloud.xyz") + " " + b, "cloud.xyz");
  expectFailure (MATCH_APP, a, "expected a source and a target");
  expectFailure (MATCH_APP, "-bogus 1 " + a + " " + b, "unknown option -bogus");
  expectFailure (MATCH_APP, a + " " + b + " -map", "needs a value");
  expectFailure (MATCH_APP, "-model " + a + " " + a + " " + b, "not a pcl_symmatch model file");
  expectFailure (MATCH_APP, "-model " + path ("k8.model") + " " + a + " " + b, "20-dimensional");
  expectFailure (MATCH_APP, "-model " + path ("none.model") + " " + a + " " + b, "none.model");
  expectFailure (MATCH_APP, "-max_distance -2 " + a + " " + b, "-max_distance");
  expectFailure (MATCH_APP, "-map " + path ("no/dir/map.txt") + " " + a + " " + b, "no/dir");

  expectFailure (SYMMETRY_APP, path ("missing.ply"), "missing.ply");
  expectFailure (SYMMETRY_APP, path ("empty.ply"), "empty.ply");
  expectFailure (SYMMETRY_APP, "-axis w " + a, "-axis");
  expectFailure (SYMMETRY_APP, "-model " + path ("k8.model") + " " + a, "20-dimensional");
  expectFailure (SYMMETRY_APP, "-frobnicate " + a, "unknown option");
  expectFailure (SYMMETRY_APP, a + " " + b, "expected one shape");
  std::ofstream (path ("short.txt")) << "0\n1\n";
  expectFailure (SYMMETRY_APP, "-truth " + path ("short.txt") + " " + a, "2 entries");
  expectFailure (MATCH_APP, "-truth " + path ("missing.txt") + " " + a + " " + b, "missing.txt");

  expectFailure (MATCH_APP, "-zoomout -zoomout_k1 10 " + a + " " + b, "-zoomout_k1 (10) must be at least");
  expectFailure (MATCH_APP, "-zoomout -zoomout_k1 many " + a + " " + b, "-zoomout_k1 must be a whole number");
  expectFailure (MATCH_APP, "-zoomout -zoomout_k1 800 " + a + " " + b, "fewer than the points");
  expectFailure (MATCH_APP, "-zoomout_k1 50 " + a + " " + b, "-zoomout_k1 needs -zoomout");
  expectFailure (MATCH_APP, "-zoomout_partial " + a + " " + b, "-zoomout_partial needs -zoomout");
  expectFailure (SYMMETRY_APP, "-zoomout_both_ways " + a, "-zoomout_both_ways needs -zoomout");
  expectFailure (MATCH_APP, "-zoomout -zoomout_partial -zoomout_both_ways " + a + " " + b, "not with -zoomout_partial");
  expectFailure (SYMMETRY_APP, "-zoomout -zoomout_partial " + a, "unknown option -zoomout_partial");
  expectFailure (SYMMETRY_APP, "-zoomout -zoomout_step 0 " + a, "-zoomout_step must be at least 1");
  expectFailure (SYMMETRY_APP, "-zoomout -zoomout_k0 -3 " + a, "-zoomout_k0");
  expectFailure (SYMMETRY_APP, "-zoomout " + a + " -zoomout_k1", "needs a value");

  expectFailure (FIGURE_APP, "-points 0 " + path ("f.ply"), "-points");
  expectFailure (FIGURE_APP, "", "expected one output file");
}

TEST_F (AppsTest, CloudsWithoutAFrameGetAMapOrOneLine)
{
  // A line, a plane and a sphere have no unique principal axes, which the default model turns
  // each cloud into: a map of every point, or one line of error, never a crash.
  const auto write = [this] (const std::string& name, const std::vector<Eigen::Vector3f>& points) {
    std::ofstream out (path (name));
    out << "ply\nformat ascii 1.0\nelement vertex " << points.size ()
        << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    for (const Eigen::Vector3f& p : points)
      out << p.x () << " " << p.y () << " " << p.z () << "\n";
  };
  std::vector<Eigen::Vector3f> line, plane, sphere;
  for (int i = 0; i < 200; ++i)
    line.emplace_back (0.01f * float (i), 0.02f * float (i), 0.5f);
  for (int i = 0; i < 400; ++i)
    plane.emplace_back (0.05f * float (i % 20), 0.3f, 0.05f * float (i / 20));
  for (int i = 0; i < 400; ++i) {
    // A Fibonacci sphere: even, with no axis longer than another.
    const float z = 1.0f - 2.0f * (float (i) + 0.5f) / 400.0f, angle = 2.39996323f * float (i);
    sphere.emplace_back (std::sqrt (1.0f - z * z) * std::cos (angle), std::sqrt (1.0f - z * z) * std::sin (angle), z);
  }
  for (const auto& [name, points] : {std::make_pair ("line.ply", line), std::make_pair ("plane.ply", plane),
                                     std::make_pair ("sphere.ply", sphere)}) {
    write (name, points);
    for (const auto& [program, args] :
         {std::make_pair (MATCH_APP, path (name) + " " + path (name) + " -map " + path ("m.map")),
          std::make_pair (SYMMETRY_APP, path (name) + " -map " + path ("m.map"))}) {
      const test::RunResult result = run (program, args);
      if (result.status == 0)
        EXPECT_EQ (readMap (path ("m.map")).size (), points.size ()) << name;
      else
        test::expectOneLineFailure (result, name, args);
      std::remove (path ("m.map").c_str ());
    }
  }
}
