#include "support/command_line.h"

#include <gtest/gtest.h>

#include <limits>

using pcl::symmatch::checkCommandLine;
using pcl::symmatch::readIntegerOption;
using pcl::symmatch::readNumberOption;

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

TEST (CommandLine, RefusesControlCharactersThatWouldSplitAMessage)
{
  std::vector<std::string> positional;
  std::string error;
  EXPECT_FALSE (check ({"-model", "m\nx", "a.ply"}, positional, error));
  EXPECT_EQ (error, "argument 2 holds a control character (a newline?): 'm?x'");
  EXPECT_FALSE (check ({"a\tb.ply"}, positional, error));
  EXPECT_EQ (error.find ('\t'), std::string::npos);
  EXPECT_TRUE (check ({"caf\xc3\xa9.ply"}, positional, error)) << error;  // UTF-8 is no control character
}

TEST (CommandLine, NumbersAreReadWholeAndFinite)
{
  const auto number = [] (const char* text, double& value, std::string& error) {
    const char* argv[] = {"program", "-lr", text};
    return readNumberOption (3, argv, "-lr", 0.0, 1.0, value, error);
  };
  std::string error;
  double value = 0.5;
  EXPECT_TRUE (number ("1e-3", value, error)) << error;
  EXPECT_EQ (value, 1e-3);
  EXPECT_TRUE (number ("+.25", value, error)) << error;
  EXPECT_EQ (value, 0.25);
  // pcl::console::parse_argument would keep the default for "abc" and read "12abc" as 12.
  for (const char* bad : {"abc", "12abc", "", " 0.5", "nan", "inf", "1e999", "0x"}) {
    value = 0.5;
    EXPECT_FALSE (number (bad, value, error)) << bad;
    EXPECT_EQ (error, std::string ("-lr must be a number, not '") + bad + "'");
    EXPECT_EQ (value, 0.5) << "a refused value is not stored";
  }
  EXPECT_FALSE (number ("1.5", value, error));
  EXPECT_EQ (error, "-lr must be at most 1, not 1.5");
  const char* absent[] = {"program", "-tau", "2"};
  EXPECT_TRUE (readNumberOption (3, absent, "-lr", 0.0, 1.0, value, error));
  EXPECT_EQ (value, 0.5) << "an absent option leaves the value alone";
}

TEST (CommandLine, WholeNumbersAreReadWholeAndInRange)
{
  const auto integer = [] (const char* text, long long& value, std::string& error) {
    const char* argv[] = {"program", "-points", text};
    return readIntegerOption (3, argv, "-points", 2, std::numeric_limits<long long>::max (), value, error);
  };
  std::string error;
  long long value = 7;
  EXPECT_TRUE (integer ("3000", value, error)) << error;
  EXPECT_EQ (value, 3000);
  EXPECT_TRUE (integer ("+12", value, error)) << error;
  EXPECT_EQ (value, 12);
  for (const char* bad : {"abc", "12abc", "", "1.5", "1e3", " 4", "99999999999999999999", "-", "+"}) {
    value = 7;
    EXPECT_FALSE (integer (bad, value, error)) << bad;
    EXPECT_EQ (error, std::string ("-points must be a whole number, not '") + bad + "'");
    EXPECT_EQ (value, 7);
  }
  EXPECT_FALSE (integer ("1", value, error));
  EXPECT_EQ (error, "-points must be at least 2, not 1");
  EXPECT_FALSE (integer ("-5", value, error));
  EXPECT_EQ (error, "-points must be at least 2, not -5");
}
