// Every program against every kind of bad input it can be given: a missing, empty, junk or
// truncated file, NaN or infinite coordinates, a one-point cloud, a file of another format,
// and wrong flag values. Each must give one line of error that names the culprit, exit
// non-zero without a signal (so without a core dump), and leave no output file behind.
#include <pcl/symmatch/model_file.h>

#include "support/program_runner.h"
#include "support/test_datasets.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace test = pcl::symmatch::test;
namespace fs = std::filesystem;
using namespace pcl::symmatch;

namespace {

/** \brief One bad input: what it is, and its bytes (none: the file does not exist). */
struct BadFile
{
  std::string kind;
  std::optional<std::string> bytes;
};

/** \brief A valid ASCII shape of the given points in the format of ext (.ply .pcd .obj .off). */
std::string
shapeText (const std::string& ext, const std::vector<std::string>& points)
{
  std::string body;
  for (const std::string& p : points)
    body += (ext == ".obj" ? "v " : "") + p + "\n";
  const std::string n = std::to_string (points.size ());
  if (ext == ".ply")
    return "ply\nformat ascii 1.0\nelement vertex " + n +
           "\nproperty float x\nproperty float y\nproperty float z\nend_header\n" + body;
  if (ext == ".pcd")
    return "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + n + "\nHEIGHT 1\nPOINTS " + n +
           "\nDATA ascii\n" + body;
  if (ext == ".off")
    return "OFF\n" + n + " 0 0\n" + body;
  return body;
}

std::vector<std::string>
gridPoints (int count)
{
  std::vector<std::string> points;
  for (int i = 0; i < count; ++i)
    points.push_back (std::to_string (0.1 * (i % 7)) + " " + std::to_string (0.13 * i) + " " +
                      std::to_string (0.05 * (i % 3)));
  return points;
}

std::string
junk ()
{
  std::mt19937 random (1);
  std::string bytes (512, '\0');
  for (char& c : bytes)
    c = char (random () & 0xff);
  return bytes;
}

/** \brief Cut in the middle of a data line: ahead of it the file is whole, the line is not. */
std::string
truncated (const std::string& text)
{
  return text.substr (0, text.rfind (' ', text.size () * 6 / 10) + 1);
}

/** \brief The bad shapes of one format; a model file's bytes stand for another format. */
std::vector<BadFile>
badShapes (const std::string& ext, const std::string& model_bytes)
{
  std::vector<std::string> with_nan = gridPoints (12), with_inf = gridPoints (12);
  with_nan[4] = "0.5 nan 0.25";
  with_inf[7] = "0.5 0.5 -inf";
  return {{"missing", std::nullopt},
          {"empty", ""},
          {"junk", junk ()},
          {"truncated", truncated (shapeText (ext, gridPoints (40)))},
          {"nan", shapeText (ext, with_nan)},
          {"inf", shapeText (ext, with_inf)},
          {"one_point", shapeText (ext, {"0.5 1 2"})},
          {"coincident", shapeText (ext, std::vector<std::string> (5, "1 1 1"))},
          {"model_file", model_bytes}};
}

class BadInputSweep : public ::testing::Test
{
protected:
  void
  SetUp () override
  {
    root_ = directory_.path ();
    ASSERT_FALSE (root_.empty ());
    fs::create_directories (root_ / "in");
    fs::create_directories (root_ / "out");
    std::ofstream (input ("good.ply")) << shapeText (".ply", gridPoints (60));
    std::ofstream (input ("good.map")) << [] {
      std::string map;
      for (int i = 0; i < 60; ++i)
        map += std::to_string (59 - i) + "\n";
      return map;
    }();
    // Models of the programs' kind (k = 20) and of another (k = 8).
    PointNetConfig k20;
    k20.point_widths = {16, 32};
    k20.global_widths = {16};
    k20.head_widths = {16};
    PointNetConfig k8 = k20;
    k8.embedding_size = 8;
    std::string error;
    ASSERT_TRUE (saveModel (EmbeddingModel (k20), input ("good.model"), error)) << error;
    ASSERT_TRUE (saveModel (EmbeddingModel (k8), input ("k8.model"), error)) << error;
    model_bytes_ = test::readFile (input ("good.model"));
  }

  std::string
  input (const std::string& name) const
  {
    return (root_ / "in" / name).string ();
  }

  std::string
  output (const std::string& name) const
  {
    return (root_ / "out" / name).string ();
  }

  /** \brief Writes bad (unless it is a missing file) as in/<kind><ext>; its path. */
  std::string
  place (const BadFile& bad, const std::string& ext) const
  {
    const std::string path = input (bad.kind + ext);
    if (bad.bytes)
      std::ofstream (path, std::ios::binary) << *bad.bytes;
    return path;
  }

  /** \brief program args fails with one line naming culprit, and out/ stays empty. */
  void
  expectRefused (const std::string& program, const std::string& args, const std::string& culprit) const
  {
    const test::RunResult result = test::runProgram (program, args, root_.string ());
    test::expectOneLineFailure (result, culprit, fs::path (program).filename ().string () + " " + args);
    for (const auto& entry : fs::directory_iterator (root_ / "out"))
      ADD_FAILURE () << fs::path (program).filename ().string () << " " << args << " left "
                     << entry.path ().filename ();
  }

  test::TemporaryDirectory directory_{"test_bad_input_sweep"};
  fs::path root_;
  std::string model_bytes_;
};

}  // namespace

TEST_F (BadInputSweep, ShapesOfEveryFormat)
{
  const std::string good = input ("good.ply"), model = " -model " + input ("good.model");
  const std::string outputs = " -map " + output ("m.map") + " -colored " + output ("c.ply");
  for (const std::string ext : {".ply", ".pcd", ".obj", ".off"})
    for (const BadFile& bad : badShapes (ext, model_bytes_)) {
      const std::string path = place (bad, ext), name = bad.kind + ext;
      expectRefused (MATCH_APP, model + outputs + " " + path + " " + good, name);
      expectRefused (MATCH_APP, model + outputs + " " + good + " " + path, name);
      expectRefused (SYMMETRY_APP, model + outputs + " " + path, name);
      expectRefused (SYMMETRY_APP, model + outputs + " -zoomout " + path, name);
    }
}

TEST_F (BadInputSweep, ModelFiles)
{
  const std::string shapes = " " + input ("good.ply") + " " + input ("good.ply");
  const std::string outputs = " -map " + output ("m.map") + " -colored " + output ("c.ply");
  const std::vector<BadFile> models = {{"missing", std::nullopt},
                                       {"empty", ""},
                                       {"junk", junk ()},
                                       {"truncated", model_bytes_.substr (0, model_bytes_.size () / 2)},
                                       {"ply_file", shapeText (".ply", gridPoints (10))},
                                       {"flipped_bit", [this] {
                                          std::string bytes = model_bytes_;
                                          bytes[bytes.size () / 3] ^= 0x10;
                                          return bytes;
                                        }()}};
  test::Cloud sphere;
  test::Triangles triangles;
  test::icosphere (1, sphere, triangles);
  const std::string evaluation = " -folder " + test::writeRemeshed (root_ / "data", sphere, triangles).string () +
                                 " -method learned,trivial -csv " + output ("e.csv") + " -svg " + output ("e.svg");
  for (const BadFile& bad : models) {
    const std::string path = place (bad, ".model"), name = bad.kind + ".model";
    expectRefused (MATCH_APP, "-model " + path + outputs + shapes, name);
    expectRefused (SYMMETRY_APP, "-model " + path + outputs + " " + input ("good.ply"), name);
    expectRefused (EVAL_APP, "-model " + path + evaluation, name);
    expectRefused (TRAIN_APP, "-init " + path + " " + output ("t.model"), name);
  }
  const std::string k8 = "-model " + input ("k8.model");
  expectRefused (MATCH_APP, k8 + outputs + shapes, "20-dimensional");
  expectRefused (SYMMETRY_APP, k8 + outputs + " " + input ("good.ply"), "20-dimensional");
  expectRefused (EVAL_APP, k8 + evaluation, "20-dimensional");
}

TEST_F (BadInputSweep, TruthMaps)
{
  const std::string outputs = " -map " + output ("m.map") + " -colored " + output ("c.ply");
  const std::string pair = " -model " + input ("good.model") + " " + input ("good.ply") + " " + input ("good.ply");
  const std::vector<BadFile> maps = {{"missing", std::nullopt},
                                     {"empty", ""},
                                     {"junk", junk ()},
                                     {"short", "0\n1\n2\n"},
                                     {"nan", "nan\n"},
                                     {"negative", "-2\n"},
                                     {"beyond",
                                      [] {
                                        std::string map;
                                        for (int i = 0; i < 60; ++i)
                                          map += std::to_string (i + 100) + "\n";
                                        return map;
                                      }()},
                                     // -1 is "no match": a truth of only -1 leaves nothing to measure.
                                     {"no_match", [] {
                                        std::string map;
                                        for (int i = 0; i < 60; ++i)
                                          map += "-1\n";
                                        return map;
                                      }()}};
  for (const BadFile& bad : maps) {
    const std::string path = place (bad, ".map"), name = bad.kind + ".map";
    expectRefused (MATCH_APP, "-truth " + path + outputs + pair, name);
    expectRefused (SYMMETRY_APP,
                   "-truth " + path + outputs + " -model " + input ("good.model") + " " + input ("good.ply"), name);
  }
}

TEST_F (BadInputSweep, DatasetFolders)
{
  test::Cloud sphere;
  test::Triangles triangles;
  test::icosphere (1, sphere, triangles);
  const std::string evaluation =
      " -csv " + output ("e.csv") + " -curve " + output ("e_curve.csv") + " -svg " + output ("e.svg");
  const std::string training = " -objective unsup -iterations 1 -points 24 -pairs 2 -validation_shapes 2 "
                               "-validation_pairs 1 -validation_rows 10 -log " +
                               output ("t.csv") + " -plot " + output ("t") + " -checkpoint " + output ("t.checkpoint") +
                               " " + output ("t.model");
  int copies = 0;
  // A copy of the ten-shape dataset with one file replaced by bad (or removed); r8 and r9
  // are its test shapes, which the evaluation reads, r0 to r7 the ones training reads.
  const auto damaged = [&] (const std::string& relative, const BadFile& bad) {
    const fs::path folder = test::writeRemeshed (root_ / ("copy" + std::to_string (copies++)), sphere, triangles);
    fs::remove (folder / relative);
    if (bad.bytes)
      std::ofstream (folder / relative, std::ios::binary) << *bad.bytes;
    return " -folder " + folder.string ();
  };
  const auto evaluate = [&] (const std::string& folder, const std::string& culprit) {
    expectRefused (EVAL_APP, "-method trivial" + folder + evaluation, culprit);
    expectRefused (EVAL_APP, "-method learned -model " + input ("good.model") + folder + evaluation, culprit);
  };
  std::vector<BadFile> shapes = badShapes (".off", model_bytes_);
  shapes.erase (shapes.begin ());  // without one of its meshes, a dataset is a smaller dataset
  // Faces, but no area: every vertex in one place.
  shapes.push_back ({"no_area", "OFF\n4 4 0\n1 1 1\n1 1 1\n1 1 1\n1 1 1\n3 0 1 2\n3 0 2 3\n3 0 3 1\n3 1 3 2\n"});
  for (const BadFile& bad : shapes) {
    evaluate (damaged ("off/r8.off", bad), "r8");
    expectRefused (TRAIN_APP, damaged ("off/r3.off", bad) + training, "r3");
  }
  const std::vector<BadFile> rows = {{"missing", std::nullopt}, {"empty", ""},         {"junk", junk ()},
                                     {"short", "1\n2\n"},       {"zero_based", "0\n"}, {"beyond", "100000\n"}};
  for (const BadFile& bad : rows) {
    evaluate (damaged ("corres/r9.vts", bad), "r9");
    expectRefused (TRAIN_APP, damaged ("corres/r5.vts", bad) + training, "r5");
    expectRefused (TRAIN_APP, damaged ("corres/r5.sym.vts", bad) + training, "r5");
  }
  const std::string nowhere = " -folder " + (root_ / "no_such_folder").string ();
  evaluate (nowhere, "no_such_folder");
  expectRefused (TRAIN_APP, nowhere + training, "no_such_folder");
}

TEST_F (BadInputSweep, TrainingCheckpoints)
{
  test::Cloud sphere;
  test::Triangles triangles;
  test::icosphere (1, sphere, triangles);
  const fs::path folder = test::writeRemeshed (root_ / "data", sphere, triangles);
  const std::vector<BadFile> checkpoints = {{"missing", std::nullopt},
                                            {"empty", ""},
                                            {"junk", junk ()},
                                            {"model_file", model_bytes_},
                                            {"truncated", model_bytes_.substr (0, 100)}};
  for (const BadFile& bad : checkpoints) {
    const std::string path = place (bad, ".checkpoint");
    expectRefused (TRAIN_APP,
                   "-resume -iterations 1 -points 24 -pairs 2 -validation_shapes 2 -folder " + folder.string () +
                       " -checkpoint " + path + " -log " + output ("t.csv") + " -plot " + output ("t") + " " +
                       output ("t.model"),
                   bad.kind + ".checkpoint");
    // What the user had is left as it was.
    EXPECT_EQ (fs::exists (path), bool (bad.bytes)) << path;
    if (bad.bytes)
      EXPECT_EQ (test::readFile (path), *bad.bytes) << path;
  }
}

TEST_F (BadInputSweep, WrongFlagValues)
{
  const std::string model = " -model " + input ("good.model") + " ";
  const std::string shape = input ("good.ply");
  const std::string match = model + "-map " + output ("m.map") + " " + shape + " " + shape;
  const std::string symmetry = model + "-map " + output ("m.map") + " " + shape;
  const std::vector<std::string> numbers = {"abc", "nan", "inf", "-inf", "1e999", "-1", "12abc", ""};
  for (const std::string& value : numbers) {
    for (const std::string flag : {"-max_distance", "-threads", "-zoomout_k1", "-average", "-average_points"})
      expectRefused (MATCH_APP,
                     flag + " '" + value + "'" + (flag == std::string ("-zoomout_k1") ? " -zoomout" : "") + match,
                     flag);
    for (const std::string flag : {"-threads", "-zoomout_k0", "-zoomout_step", "-max_distance", "-average"})
      expectRefused (SYMMETRY_APP, flag + " '" + value + "' -zoomout" + symmetry, flag);
    for (const std::string flag : {"-points", "-seed", "-pose", "-max_angle"})
      expectRefused (FIGURE_APP, flag + " '" + value + "' " + output ("f.ply"), flag);
    for (const std::string flag : {"-points", "-pool", "-iterations", "-pairs", "-lr", "-max_angle", "-threads"})
      expectRefused (TRAIN_SYNTHETIC_APP, flag + " '" + value + "' " + output ("s.model"), flag);
  }
  test::Cloud sphere;
  test::Triangles triangles;
  test::icosphere (1, sphere, triangles);
  const std::string folder = " -folder " + test::writeRemeshed (root_ / "data", sphere, triangles).string () + " ";
  for (const std::string& value : numbers) {
    for (const std::string flag : {"-pairs", "-threads", "-normal_radius", "-fpfh_radius", "-shot_radius",
                                   "-noise_seed", "-max_distance", "-average"})
      expectRefused (EVAL_APP,
                     flag + " '" + value + "'" + folder + "-method trivial,fpfh,shot -csv " + output ("e.csv"), flag);
    for (const std::string flag :
         {"-lr",     "-gamma",      "-tau",         "-k",         "-local_radius",   "-pairs",
          "-points", "-iterations", "-minutes",     "-comm_rows", "-noise",          "-outliers",
          "-scale",  "-rotation",   "-mirror",      "-partial",   "-validate_every", "-checkpoint_every",
          "-seed",   "-threads",    "-memory_limit"})
      expectRefused (TRAIN_APP, flag + " '" + value + "'" + folder + output ("t.model"), flag);
  }
  // The parts' size alone, without the rounds it is for.
  expectRefused (MATCH_APP, "-average_points 500" + match, "-average");
  expectRefused (SYMMETRY_APP, "-average_points 500" + symmetry, "-average");
  // Words where a word is wanted, but not one of the right ones.
  expectRefused (SYMMETRY_APP, "-axis w" + symmetry, "-axis");
  expectRefused (EVAL_APP, "-task pose" + folder, "-task");
  expectRefused (EVAL_APP, "-split validation" + folder, "-split");
  expectRefused (EVAL_APP, "-zoomout -zoomout_basis voxel" + folder, "-zoomout_basis");
  expectRefused (TRAIN_APP, "-objective best" + folder + output ("t.model"), "objective");
  expectRefused (TRAIN_APP, "-subsampling grid" + folder + output ("t.model"), "subsampling");
  expectRefused (TRAIN_APP, "-schedule step" + folder + output ("t.model"), "schedule");
  expectRefused (TRAIN_APP, "-mirror 0.5 -mirror_truth guessed" + folder + output ("t.model"), "mirror_truth");
  expectRefused (TRAIN_SYNTHETIC_APP, "-objective best " + output ("s.model"), "objective");
}

TEST_F (BadInputSweep, AnUnwritableOutputStopsTheProgramBeforeItWritesAnything)
{
  const std::string model = " -model " + input ("good.model") + " ", shape = input ("good.ply");
  const std::string nowhere = (root_ / "out" / "none").string ();
  expectRefused (MATCH_APP,
                 model + "-map " + output ("m.map") + " -colored " + nowhere + "/c.ply " + shape + " " + shape, "none");
  expectRefused (SYMMETRY_APP, model + "-colored " + output ("c.ply") + " -map " + nowhere + "/m.map " + shape, "none");
  expectRefused (FIGURE_APP, "-points 50 -symmetry " + nowhere + "/s.map " + output ("f.ply"), "none");
  expectRefused (TRAIN_SYNTHETIC_APP, "-iterations 1 " + nowhere + "/s.model", "none");
  test::Cloud sphere;
  test::Triangles triangles;
  test::icosphere (1, sphere, triangles);
  const std::string folder = " -folder " + test::writeRemeshed (root_ / "data", sphere, triangles).string () + " ";
  expectRefused (EVAL_APP, folder + "-method trivial -csv " + output ("e.csv") + " -svg " + nowhere + "/e.svg", "none");
  expectRefused (TRAIN_APP, folder + "-iterations 1 -log " + nowhere + "/t.csv " + output ("t.model"), "none");
}
