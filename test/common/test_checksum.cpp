#include "common/checksum.h"

#include <gtest/gtest.h>

#include <string>

TEST (Checksum, MatchesTheStandardCheckValueAndChains)
{
  // "123456789" is the standard check input of CRC-32; 0xCBF43926 its published value.
  const std::string text = "123456789";
  EXPECT_EQ (pcl::symmatch::crc32 (text.data (), text.size ()), 0xCBF43926u);
  EXPECT_EQ (pcl::symmatch::crc32 (text.data () + 4, 5, pcl::symmatch::crc32 (text.data (), 4)), 0xCBF43926u);
}
