#include "common/checksum.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>

namespace {

// The definition, a bit at a time: the oracle for the table-driven version.
std::uint32_t
bitwiseCrc32 (const std::string& bytes)
{
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const char byte : bytes) {
    crc ^= static_cast<unsigned char> (byte);
    for (int bit = 0; bit < 8; ++bit)
      crc = (crc & 1u) ? 0xEDB88320u ^ (crc >> 1) : crc >> 1;
  }
  return crc ^ 0xFFFFFFFFu;
}

}  // namespace

TEST (Checksum, MatchesTheStandardCheckValueAndChains)
{
  // "123456789" is the standard check input of CRC-32; 0xCBF43926 its published value.
  const std::string text = "123456789";
  EXPECT_EQ (pcl::symmatch::crc32 (text.data (), text.size ()), 0xCBF43926u);
  EXPECT_EQ (pcl::symmatch::crc32 (text.data () + 4, 5, pcl::symmatch::crc32 (text.data (), 4)), 0xCBF43926u);
}

TEST (Checksum, EveryLengthOffsetAndSplitAgreesWithTheDefinition)
{
  std::mt19937 random (7);
  std::string bytes (200, '\0');
  for (char& byte : bytes)
    byte = static_cast<char> (random () & 0xFFu);
  for (std::size_t offset = 0; offset < 8; ++offset)
    for (std::size_t size = 0; offset + size <= 64; ++size) {
      // Read in place, so that the words start at every alignment.
      ASSERT_EQ (pcl::symmatch::crc32 (bytes.data () + offset, size), bitwiseCrc32 (bytes.substr (offset, size)))
          << offset << " " << size;
    }
  const std::uint32_t whole = bitwiseCrc32 (bytes);
  for (std::size_t split = 0; split <= bytes.size (); split += 13)
    EXPECT_EQ (pcl::symmatch::crc32 (bytes.data () + split, bytes.size () - split,
                                     pcl::symmatch::crc32 (bytes.data (), split)),
               whole);
}
