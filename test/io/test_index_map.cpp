#include <pcl/symmatch/shape_io.h>

#include "support/shape_files.h"

#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <utility>
#include <vector>

using namespace pcl::symmatch;
using namespace pcl::symmatch::test;

TEST_F (ShapeIoTest, IndexMapRoundTrips)
{
  const std::vector<int> map = {3, 0, 2, 2, std::numeric_limits<int>::max (), 1};
  std::string error;
  ASSERT_TRUE (saveIndexMap (path ("m.txt"), map, error)) << error;
  EXPECT_EQ ("3\n0\n2\n2\n2147483647\n1\n", readBytes (path ("m.txt")));
  std::vector<int> loaded;
  ASSERT_TRUE (loadIndexMap (path ("m.txt"), loaded, error)) << error;
  EXPECT_EQ (map, loaded);

  for (const std::string text : {"3\n0\n2", "3\r\n0\r\n2\r\n", " 3\n\t0 \n2\n", "003\n0\n2\n"}) {
    writeFile (path ("t.txt"), text);
    ASSERT_TRUE (loadIndexMap (path ("t.txt"), loaded, error)) << error;
    EXPECT_EQ ((std::vector<int>{3, 0, 2}), loaded);
  }
}

TEST_F (ShapeIoTest, NoMatchEntriesRoundTrip)
{
  // -1: a point with no match (a partial target lacks its partner), even every point.
  for (const std::vector<int>& map : {std::vector<int>{3, -1, 0, -1}, std::vector<int>{-1, -1, -1}}) {
    std::string error;
    ASSERT_TRUE (saveIndexMap (path ("m.txt"), map, error)) << error;
    std::vector<int> loaded;
    ASSERT_TRUE (loadIndexMap (path ("m.txt"), loaded, error)) << error;
    EXPECT_EQ (map, loaded);
  }
  EXPECT_EQ ("-1\n-1\n-1\n", readBytes (path ("m.txt")));
  writeFile (path ("t.txt"), " -1 \r\n2");
  std::vector<int> loaded;
  std::string error;
  ASSERT_TRUE (loadIndexMap (path ("t.txt"), loaded, error)) << error;
  EXPECT_EQ ((std::vector<int>{-1, 2}), loaded);
  for (const std::string text : {"-01\n", "- 1\n", "-1-1\n", "--1\n"}) {
    writeFile (path ("bad.txt"), text);
    EXPECT_FALSE (loadIndexMap (path ("bad.txt"), loaded, error)) << text;
  }
}

TEST_F (ShapeIoTest, MalformedIndexMapsAreRejected)
{
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "empty file"},
      {"1\n2\n\n", "line 3: empty line"},
      {"1\n\n2\n", "line 2: empty line"},
      {"1\n-2\n", "line 2: index '-2' is negative"},
      {"1\n+2\n", "not a non-negative integer"},
      {"1\n2 3\n", "found 2 values"},
      {"1\n2.5\n", "not a non-negative integer"},
      {"1\n0x10\n", "not a non-negative integer"},
      {"abc\n", "line 1: index 'abc'"},
      {"2147483648\n", "too large"},
      {"99999999999999999999999\n", "too large"},
      {std::string ("1\n\0\n", 4), "not a non-negative integer"},
  };
  for (const auto& [text, reason] : cases) {
    SCOPED_TRACE (reason);
    writeFile (path ("bad.txt"), text);
    std::vector<int> map = {42};
    std::string error;
    EXPECT_FALSE (loadIndexMap (path ("bad.txt"), map, error));
    EXPECT_MENTIONS (error, reason);
    EXPECT_MENTIONS (error, "bad.txt");
    EXPECT_EQ (std::string::npos, error.find ('\n')) << error;
    EXPECT_EQ (std::vector<int>{42}, map);
  }
  std::vector<int> map;
  std::string error;
  EXPECT_FALSE (loadIndexMap (path ("missing.txt"), map, error));
  EXPECT_MENTIONS (error, "No such file");
}

TEST_F (ShapeIoTest, UnloadableIndexMapsAreNotSaved)
{
  std::string error;
  ASSERT_TRUE (saveIndexMap (path ("m.txt"), {1, 2}, error)) << error;
  EXPECT_FALSE (saveIndexMap (path ("m.txt"), {}, error));
  EXPECT_MENTIONS (error, "empty");
  EXPECT_FALSE (saveIndexMap (path ("m.txt"), {1, -2, 2}, error));  // -1 is no match; -2 nothing
  EXPECT_MENTIONS (error, "entry 1 is negative");
  EXPECT_EQ ("1\n2\n", readBytes (path ("m.txt")));
  EXPECT_FALSE (directory_.hasTemporaryFiles ());
}
