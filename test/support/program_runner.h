#pragma once
// Runs a command-line program as a user runs it, for the tests of the programs.

#include "support/temporary_directory.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>

namespace pcl {
namespace symmatch {
namespace test {

struct RunResult
{
  int status;  // exit code, or 128 + signal
  std::string output, errors;
};

inline std::string
readFile (const std::string& path)
{
  std::ifstream in (path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf ();
  return text.str ();
}

/** \brief Runs "program args" through the shell, its stdout and stderr kept in files in scratch. */
inline RunResult
runProgram (const std::string& program, const std::string& args, const std::string& scratch)
{
  const std::string out = scratch + "/stdout.txt", err = scratch + "/stderr.txt";
  const int raw = std::system ((program + " " + args + " > " + out + " 2> " + err).c_str ());
  return {WIFEXITED (raw) ? WEXITSTATUS (raw) : 128 + WTERMSIG (raw), readFile (out), readFile (err)};
}

/** \brief A failure is a non-zero exit, not a signal, with one line of error that says why. */
inline void
expectOneLineFailure (const RunResult& result, const std::string& reason, const std::string& args)
{
  EXPECT_NE (result.status, 0) << args;
  EXPECT_LT (result.status, 128) << "killed by a signal: " << args;
  EXPECT_EQ (std::count (result.errors.begin (), result.errors.end (), '\n'), 1) << args << "\n" << result.errors;
  EXPECT_NE (result.errors.find (reason), std::string::npos) << args << "\n" << result.errors;
}

/** \brief A test of one program, with a scratch folder of its own. */
class ProgramTest : public ::testing::Test
{
protected:
  ProgramTest (std::string program, const std::string& prefix)
  : program_ (std::move (program)), directory_ (prefix), root_ (directory_.path ())
  {}

  RunResult
  run (const std::string& args) const
  {
    return runProgram (program_, args, root_.string ());
  }

  void
  expectFailure (const std::string& args, const std::string& reason) const
  {
    expectOneLineFailure (run (args), reason, args);
  }

  std::string
  path (const std::string& name) const
  {
    return (root_ / name).string ();
  }

  std::string program_;
  TemporaryDirectory directory_;
  std::filesystem::path root_;
};

}  // namespace test
}  // namespace symmatch
}  // namespace pcl
