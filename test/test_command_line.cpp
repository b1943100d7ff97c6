#include <pcl/symmatch/command_line.h>

#include <gtest/gtest.h>

using pcl::symmatch::checkCommandLine;

namespace {

bool
check (std::vector<const char*> args, std::vector<std::string>& positional, std::string& error)
{
  args.insert (args.begin (), "program");
  return checkCommandLine (int (args.size ()), args.data (), {"-points", "-model"}, {"-zoomout"}, positional, error);
}

}  // namespace

TEST (CommandLine, SeparatesOptionsSwitchesAndFiles)
{
  std::vector<std::string> positional;
  std::string error;
  ASSERT_TRUE (check ({"a.ply", "-points", "-3", "-zoomout", "-", "b.ply", "-model", "m"}, positional, error)) << error;
  EXPECT_EQ (positional, (std::vector<std::string>{"a.ply", "-", "b.ply"}));
  ASSERT_TRUE (check ({"-.5"}, positional, error)) << error;  // a negative number is an argument
  EXPECT_EQ (positional, (std::vector<std::string>{"-.5"}));
}

TEST (CommandLine, RefusesUnknownMissingAndRepeatedOptions)
{
  std::vector<std::string> positional;
  std::string error;
  EXPECT_FALSE (check ({"-bogus", "1"}, positional, error));
  EXPECT_EQ (error, "unknown option -bogus (-h lists the options)");
  EXPECT_FALSE (check ({"a", "-points"}, positional, error));
  EXPECT_EQ (error, "option -points needs a value");
  // PCL's parser would silently take the first of two values.
  EXPECT_FALSE (check ({"-points", "48", "-points", "1"}, positional, error));
  EXPECT_EQ (error, "option -points given twice");
  EXPECT_FALSE (check ({"-zoomout", "-zoomout"}, positional, error));
  EXPECT_EQ (error, "option -zoomout given twice");
}
