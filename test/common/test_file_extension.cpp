#include "common/file_extension.h"

#include <gtest/gtest.h>

using pcl::symmatch::lowercaseExtension;

TEST (LowercaseExtension, IsTheLastExtensionWithItsDotInLowerCase)
{
  EXPECT_EQ (".off", lowercaseExtension ("shapes/Cat.OFF"));
  EXPECT_EQ (".ply", lowercaseExtension ("a.b/c.tar.PlY"));
  EXPECT_EQ (".pcd", lowercaseExtension (std::filesystem::path ("x") / "y.pcd"));
}

TEST (LowercaseExtension, IsEmptyWithoutOne)
{
  EXPECT_EQ ("", lowercaseExtension ("shapes/cat"));
  EXPECT_EQ ("", lowercaseExtension ("dir.off/"));
  EXPECT_EQ ("", lowercaseExtension (".hidden"));
  EXPECT_EQ (".", lowercaseExtension ("cat."));
}
