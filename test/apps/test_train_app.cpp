// pcl_symmatch_train, run as a user runs it, on small datasets written by the tests.
#include <pcl/symmatch/model_file.h>

#include "support/program_runner.h"
#include "support/temporary_directory.h"
#include "support/test_datasets.h"

#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

namespace test = pcl::symmatch::test;
namespace fs = std::filesystem;

namespace {

// Small enough that an iteration takes a few tens of milliseconds.
const std::string kSmall = " -validation_shapes 2 -validation_pairs 2 -validation_rows 20 -points 48 -pairs 2";

class TrainAppTest : public test::ProgramTest
{
protected:
  TrainAppTest () : ProgramTest (TRAIN_APP, "test_train_app") {}

  void
  SetUp () override
  {
    ASSERT_FALSE (root_.empty ());
    test::icosphere (2, sphere_, triangles_);
    folder_ = test::writeRemeshed (root_, sphere_, triangles_).string ();
  }

  /** \brief Starts the program in the background; its process id. */
  pid_t
  start (const std::string& args) const
  {
    const std::string command = std::string ("exec ") + TRAIN_APP + " " + args + " > " + (root_ / "bg.out").string () +
                                " 2> " + (root_ / "bg.err").string ();
    const pid_t pid = ::fork ();
    if (pid == 0) {
      ::execl ("/bin/sh", "sh", "-c", command.c_str (), static_cast<char*> (nullptr));
      ::_exit (127);
    }
    return pid;
  }

  static int
  waitFor (pid_t pid)
  {
    int status = 0;
    ::waitpid (pid, &status, 0);
    return WIFEXITED (status) ? WEXITSTATUS (status) : 128 + WTERMSIG (status);
  }

  std::string folder_;
  test::Cloud sphere_;
  test::Triangles triangles_;
};

/** \brief The log without its wall-time column, which no two runs share. */
std::string
logWithoutTimes (const std::string& path)
{
  std::string kept;
  std::stringstream lines (test::readFile (path));
  for (std::string line; std::getline (lines, line);)
    kept += line.substr (0, line.rfind (',')) + "\n";
  return kept;
}

}  // namespace

TEST_F (TrainAppTest, TrainsAndWritesModelLogPlotsAndCheckpoint)
{
  const test::RunResult result =
      run ("-folder " + folder_ + kSmall + " -iterations 6 -validate_every 3 -checkpoint_every 2 " + path ("a.model"));
  ASSERT_EQ (result.status, 0) << result.errors;
  std::string error;
  ASSERT_TRUE (pcl::symmatch::loadModel (path ("a.model"), error)) << error;
  for (const char* name : {"a.checkpoint", "a.csv", "a_loss.svg", "a_validation.svg"})
    EXPECT_TRUE (fs::is_regular_file (root_ / name)) << name;
  // A row at every checkpoint and validation: iterations 2, 3, 4, 6.
  EXPECT_EQ (logWithoutTimes (path ("a.csv")).substr (0, 29), "iteration,loss,nn,regularizer");
  std::stringstream log (test::readFile (path ("a.csv")));
  std::vector<std::string> iterations;
  for (std::string line; std::getline (log, line);)
    iterations.push_back (line.substr (0, line.find (',')));
  EXPECT_EQ (iterations, (std::vector<std::string>{"iteration", "2", "3", "4", "6"}));
  EXPECT_NE (result.output.find ("best validation error"), std::string::npos) << result.output;
  // The speed line gives the steps after the first apart, the figure the benchmark predicts.
  EXPECT_NE (result.output.find ("6 iterations in"), std::string::npos) << result.output;
  EXPECT_NE (result.output.find ("; after the first step "), std::string::npos) << result.output;
}

/** \brief The loss, L_NN and regulariser columns of a log's rows. */
std::vector<double>
logLosses (const std::string& path)
{
  std::vector<double> values;
  std::stringstream lines (test::readFile (path));
  std::string line;
  std::getline (lines, line);  // header
  while (std::getline (lines, line)) {
    std::stringstream fields (line);
    std::string field;
    std::getline (fields, field, ',');  // iteration
    for (int c = 0; c < 3 && std::getline (fields, field, ','); ++c)
      values.push_back (std::stod (field));
  }
  return values;
}

TEST_F (TrainAppTest, TheDataUnitChangesNeitherTheLossesNorTheModelScale)
{
  // The same shapes in millimetres: L_NN must not grow a millionfold against the commutativity
  // term, or gamma would mean something else for every unit.
  const std::string millimetres = test::writeRemeshed (root_ / "mm", sphere_, triangles_, 1000.0f).string ();
  const std::string common = kSmall + " -iterations 4 -validate_every 2 -threads 1 ";
  ASSERT_EQ (run ("-folder " + folder_ + common + path ("m.model")).status, 0);
  const test::RunResult result = run ("-folder " + millimetres + common + path ("mm.model"));
  ASSERT_EQ (result.status, 0) << result.errors;
  const std::vector<double> metres = logLosses (path ("m.csv")), scaled = logLosses (path ("mm.csv"));
  ASSERT_EQ (metres.size (), 6u);
  ASSERT_EQ (scaled.size (), metres.size ());
  for (std::size_t i = 0; i < metres.size (); ++i)
    EXPECT_NEAR (scaled[i], metres[i], 1e-3 * std::abs (metres[i])) << i;
  std::string error;
  const auto a = pcl::symmatch::loadModel (path ("m.model"), error),
             b = pcl::symmatch::loadModel (path ("mm.model"), error);
  ASSERT_TRUE (a && b) << error;
  EXPECT_EQ (a->getNormalization ().target_rms, b->getNormalization ().target_rms);
}

TEST_F (TrainAppTest, ResumedRunWritesTheModelOfTheUninterruptedRun)
{
  const std::string common = "-folder " + folder_ + kSmall + " -validate_every 2 -checkpoint_every 2 ";
  ASSERT_EQ (run (common + "-iterations 8 " + path ("whole.model")).status, 0);
  ASSERT_EQ (run (common + "-iterations 4 " + path ("part.model")).status, 0);
  const test::RunResult resumed = run (common + "-iterations 8 -resume " + path ("part.model"));
  ASSERT_EQ (resumed.status, 0) << resumed.errors;
  EXPECT_NE (resumed.output.find ("resumed at iteration 4"), std::string::npos) << resumed.output;
  EXPECT_EQ (test::readFile (path ("part.model")), test::readFile (path ("whole.model")));
  EXPECT_EQ (logWithoutTimes (path ("part.csv")), logWithoutTimes (path ("whole.csv")));
}

TEST_F (TrainAppTest, ProgressCountsTheWholeRunAndKnowsTheTimeLimit)
{
  const std::string common = "-folder " + folder_ + kSmall + " -validate_every 2 -checkpoint_every 2 ";
  ASSERT_EQ (run (common + "-iterations 4 " + path ("p.model")).status, 0);
  const test::RunResult resumed = run (common + "-iterations 8 -resume " + path ("p.model"));
  ASSERT_EQ (resumed.status, 0) << resumed.errors;
  EXPECT_NE (resumed.errors.find ("] 8/8 iterations"), std::string::npos) << resumed.errors;
  // A run the clock will stop long before its iterations end says so in its ETA.
  const test::RunResult limited = run (common + "-iterations 100000 -minutes 0.02 " + path ("l.model"));
  ASSERT_EQ (limited.status, 0) << limited.errors;
  EXPECT_NE (limited.errors.find ("/100000 iterations"), std::string::npos) << limited.errors;
  EXPECT_NE (limited.errors.find (" (time limit)"), std::string::npos) << limited.errors;
}

TEST_F (TrainAppTest, SigtermWritesACheckpointThatResumes)
{
  const std::string common = "-folder " + folder_ + kSmall + " -checkpoint_every 1000 -validate_every 1000 ";
  const pid_t pid = start (common + "-iterations 100000 " + path ("t.model"));
  // Wait until it trains: the first progress line is printed at 10 % only, so wait on time.
  std::this_thread::sleep_for (std::chrono::seconds (4));
  ::kill (pid, SIGTERM);
  EXPECT_EQ (waitFor (pid), 128 + SIGTERM);
  const std::string errors = test::readFile (path ("bg.err"));
  EXPECT_NE (errors.find ("continue with -resume"), std::string::npos) << errors;
  ASSERT_TRUE (fs::is_regular_file (path ("t.checkpoint")));
  std::string error;
  EXPECT_TRUE (pcl::symmatch::loadModel (path ("t.model"), error)) << error;
  // The stop was at some iteration past 0; two more finish the run.
  const test::RunResult resumed = run (common + "-iterations 100000 -minutes 0.01 -resume " + path ("t.model"));
  EXPECT_EQ (resumed.status, 0) << resumed.errors;
  EXPECT_NE (resumed.output.find ("resumed at iteration"), std::string::npos) << resumed.output;
  EXPECT_EQ (resumed.output.find ("resumed at iteration 0 "), std::string::npos) << resumed.output;
}

TEST_F (TrainAppTest, SigkillAtRandomMomentsNeverLeavesABrokenCheckpoint)
{
  const std::string args = "-folder " + folder_ + kSmall + " -checkpoint_every 1 -validate_every 3 -iterations 100000 ";
  std::srand (17);
  bool started = false;
  int inside_writes = 0;
  for (int round = 0; round < 6; ++round) {
    const pid_t pid = start (args + (started ? "-resume " : "") + path ("k.model"));
    // The first kill waits for the first checkpoint, however slow the build (sanitizers).
    for (int waited = 0; !started && !fs::exists (path ("k.checkpoint")) && waited < 3000; ++waited)
      std::this_thread::sleep_for (std::chrono::milliseconds (100));
    std::this_thread::sleep_for (std::chrono::milliseconds (1200 + std::rand () % 1500));
    ::kill (pid, SIGKILL);
    EXPECT_EQ (waitFor (pid), 128 + SIGKILL);
    // A temporary file left beside an output means the kill landed inside its write.
    for (const auto& entry : fs::directory_iterator (root_))
      if (entry.path ().filename ().string ().find (".tmp.") != std::string::npos) {
        ++inside_writes;
        fs::remove (entry.path ());
      }
    started = started || fs::exists (path ("k.checkpoint"));
    if (started) {
      // Whatever moment the kill hit, the checkpoint is whole: a resume accepts it.
      const test::RunResult check = run (args + "-minutes 0.001 -resume " + path ("k.model"));
      ASSERT_EQ (check.status, 0) << "round " << round << ": " << check.errors;
    }
  }
  EXPECT_TRUE (started);
  std::cout << "kills that landed inside a write: " << inside_writes << " of 6\n";
}

TEST_F (TrainAppTest, TwoMpiProcessesTakeTheStepsOfOneProcess)
{
  if (std::system ("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP () << "no mpirun (Debian's mpi-default-bin): skipped";
  const std::string args =
      "-folder " + folder_ + kSmall + " -iterations 3 -checkpoint_every 1 -validate_every 3 -threads 1 ";
  const test::RunResult one = run (args + path ("one.model"));
  ASSERT_EQ (one.status, 0) << one.errors;
  const test::RunResult two =
      test::runProgram ("mpirun --allow-run-as-root --oversubscribe -np 2 " + std::string (TRAIN_APP),
                        args + path ("two.model"), root_.string ());
  ASSERT_EQ (two.status, 0) << two.errors;
  EXPECT_NE (two.output.find ("2 processes"), std::string::npos) << two.output;
  // Each row's mean loss agrees up to the order in which the processes' sums were added: to
  // 1e-6 on the first row (the same pairs, the same parameters), to 1e-3 after it, where Adam's
  // first steps move a parameter whose gradient is only rounding (a bias before a batch norm)
  // by a whole learning rate either way. Measured at the third row: 3e-5 with Eigen's
  // products, 1.1e-4 with OpenBLAS's.
  std::stringstream a (test::readFile (path ("one.csv"))), b (test::readFile (path ("two.csv")));
  std::string line_a, line_b;
  std::getline (a, line_a);
  std::getline (b, line_b);
  int rows = 0;
  while (std::getline (a, line_a) && std::getline (b, line_b)) {
    const double loss_a = std::stod (line_a.substr (line_a.find (',') + 1));
    const double loss_b = std::stod (line_b.substr (line_b.find (',') + 1));
    EXPECT_NEAR (loss_a, loss_b, (rows == 0 ? 1e-6 : 1e-3) * loss_a) << line_a << " / " << line_b;
    EXPECT_EQ (line_a.substr (0, line_a.find (',')), line_b.substr (0, line_b.find (',')));
    ++rows;
  }
  EXPECT_EQ (rows, 3);
}

TEST_F (TrainAppTest, ReferenceOnlyRemakesTheReferenceOfATrainedModel)
{
  const std::string folder = "-folder " + folder_ + kSmall + " -frame principal ";
  ASSERT_EQ (run (folder + "-iterations 2 " + path ("p.model")).status, 0);
  // A model of an earlier build: its reference, without the turned one.
  std::string error;
  const pcl::symmatch::EmbeddingModel::Ptr trained = pcl::symmatch::loadModel (path ("p.model"), error);
  ASSERT_NE (nullptr, trained) << error;
  ASSERT_GT (trained->getTurnedReference ().rows (), 0);
  pcl::symmatch::EmbeddingModel old = *trained;
  old.setTurnedReference (Eigen::MatrixXf ());
  ASSERT_TRUE (pcl::symmatch::saveModel (old, path ("old.model"), error)) << error;
  // Remade from the same shapes: the file training wrote, byte for byte.
  ASSERT_EQ (run (folder + "-init " + path ("old.model") + " -reference_only " + path ("new.model")).status, 0);
  EXPECT_EQ (test::readFile (path ("new.model")), test::readFile (path ("p.model")));
  expectFailure ("-folder " + folder_ + kSmall + " -reference_only " + path ("d.model"),
                 "-reference_only remakes the reference of a -init model trained with -frame principal");
  expectFailure ("-folder " + folder_ + kSmall + " -init " + path ("old.model") + " -reference_only " +
                     path ("d.model"),
                 "normalises its input otherwise");
}

TEST_F (TrainAppTest, TrainsOnSeveralDatasets)
{
  // Two datasets of different rows (remeshed, and one vertex order without symmetry): pairs
  // are drawn within each, and each is validated on its own held-out shapes.
  const std::string poses = test::writePoses (root_, sphere_, triangles_).string ();
  const test::RunResult result = run ("-folder " + folder_ + "," + poses + kSmall +
                                      " -objective nn -iterations 6 -validate_every 3 " + path ("two.model"));
  ASSERT_EQ (result.status, 0) << result.errors;
  for (const std::string& folder : {folder_, poses}) {
    const std::string name = fs::path (folder).filename ().string () + ": ";
    EXPECT_NE (result.output.find (name), std::string::npos) << name << "\n" << result.output;
  }
  std::string error;
  EXPECT_TRUE (pcl::symmatch::loadModel (path ("two.model"), error)) << error;
  expectFailure ("-folder " + folder_ + ",," + poses + kSmall + " " + path ("d.model"), "has an empty entry");
  expectFailure ("-folder " + folder_ + "," + folder_ + kSmall + " " + path ("d.model"), "twice");
  // The objective's symmetry ground truth is needed from every dataset.
  expectFailure ("-folder " + folder_ + "," + poses + kSmall + " " + path ("d.model"), "needs symmetry");
}

TEST_F (TrainAppTest, BadInputGetsOneLineAndFailure)
{
  const std::string folder = "-folder " + folder_ + kSmall + " ";
  ASSERT_EQ (run (folder + "-iterations 1 " + path ("b.model")).status, 0);
  expectFailure (folder + "-iterations 2 " + path ("b.model"), "continue that run with -resume");
  expectFailure (folder + "-iterations 2 -resume " + path ("c.model"), "cannot open");
  expectFailure (folder + "-iterations 2 -lr 0.002 -resume " + path ("b.model"), "other options");
  expectFailure (folder + "-iterations 2 -nn_loss likelihood -resume " + path ("b.model"), "other options");
  // Fine-tuning starts from a model of the same architecture, and only a new run.
  ASSERT_EQ (run (folder + "-iterations 1 -init " + path ("b.model") + " " + path ("f.model")).status, 0);
  expectFailure (folder + "-iterations 2 -resume -init " + path ("f.model") + " " + path ("b.model"),
                 "give one of them");
  expectFailure (folder + "-k 4 -init " + path ("b.model") + " " + path ("d.model"), "embedding size 20");
  // A model without local support grows it; one with another radius is another network.
  ASSERT_EQ (run (folder + "-iterations 1 -local_radius 0.5 -init " + path ("b.model") + " " + path ("g.model")).status,
             0);
  expectFailure (folder + "-local_radius 0.25 -init " + path ("g.model") + " " + path ("d.model"),
                 "local radius 0.5) differs from this run's (embedding size 20, local radius 0.25)");
  expectFailure (folder + "-local_radius -1 " + path ("d.model"), "-local_radius");
  expectFailure (folder + "-init " + path ("none.model") + " " + path ("d.model"), "none.model");
  expectFailure (folder + "-objective supervised " + path ("d.model"), "unknown objective 'supervised'");
  expectFailure (folder + "-nn_loss centroid " + path ("d.model"), "unknown nn_loss 'centroid'");
  expectFailure (folder + "-subsampling grid " + path ("d.model"), "unknown subsampling 'grid'");
  expectFailure (folder + "-uneven 0.5 " + path ("d.model"), "uneven density needs surface subsampling");
  expectFailure (folder + "-frame upright " + path ("d.model"), "unknown frame 'upright'");
  expectFailure (folder + "-frame principal -rotation 1 " + path ("d.model"), "rotation augmentation has no effect");
  expectFailure (folder + "-schedule step " + path ("d.model"), "unknown schedule 'step'");
  expectFailure ("-folder " + folder_ + " -points 1 " + path ("d.model"), "-points must be at least 2");
  // 8 pairs of 20000 points: soft maps of 1.6 GB, over 10 GB a step; refused before it is allocated.
  expectFailure ("-folder " + folder_ + " -validation_shapes 2 -points 20000 -memory_limit 4 " + path ("d.model"),
                 "more than the memory limit of 4.0 GB");
  expectFailure (folder + "-points 10 " + path ("d.model"), "option -points given twice");
  expectFailure (folder + "-outliers 1 " + path ("d.model"), "outlier fraction");
  expectFailure (folder + "-mirror 1.5 " + path ("d.model"), "mirror probability");
  expectFailure (folder + "-bogus 1 " + path ("d.model"), "unknown option");
  expectFailure (folder, "expected one output model path");
  expectFailure (folder + path ("no/such/d.model"), "no folder");
  expectFailure ("-folder " + path ("nothing") + " " + path ("d.model"), "does not exist");
  expectFailure ("-folder " + folder_ + " -validation_shapes 7 " + path ("d.model"), "too few");
  const std::string poses = test::writePoses (root_, sphere_, triangles_).string ();
  expectFailure ("-folder " + poses + kSmall + " " + path ("d.model"), "needs symmetry");
  expectFailure (folder + "-mirror 0.5 -mirror_truth guessed " + path ("d.model"), "unknown mirror_truth 'guessed'");
  expectFailure (folder + "-objective unsup -mirror_truth nearest " + path ("d.model"), "mirror probability is 0");
  expectFailure (folder + "-mirror 0.5 -mirror_truth nearest " + path ("d.model"), "needs the ground truth itself");
  // Shapes without symmetry ground truth get mirror images all the same, from their geometry.
  const test::RunResult mirrored =
      run ("-folder " + poses + kSmall + " -objective unsup -mirror 0.5 -mirror_truth nearest -iterations 2 " +
           path ("n.model"));
  EXPECT_EQ (mirrored.status, 0) << mirrored.errors;
  // A checkpoint of another kind of file is refused, not trusted.
  std::ofstream (path ("e.checkpoint")) << "not a checkpoint at all";
  expectFailure (folder + "-resume " + path ("e.model"), "checksum");
}
