#include "common/checksum.h"

#include <array>

namespace pcl {
namespace symmatch {

namespace {

constexpr std::array<std::uint32_t, 256>
makeCrcTable ()
{
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int bit = 0; bit < 8; ++bit)
      c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[i] = c;
  }
  return table;
}

constexpr std::array<std::uint32_t, 256> kCrcTable = makeCrcTable ();

}  // namespace

std::uint32_t
crc32 (const char* data, std::size_t size, std::uint32_t previous)
{
  std::uint32_t crc = previous ^ 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i)
    crc = kCrcTable[(crc ^ static_cast<unsigned char> (data[i])) & 0xFFu] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

}  // namespace symmatch
}  // namespace pcl
