#include "common/checksum.h"

#include <array>

namespace pcl {
namespace symmatch {

namespace {

using CrcTables = std::array<std::array<std::uint32_t, 256>, 8>;

/** \brief Slicing-by-8 tables: tables[0] is the byte-at-a-time table, tables[k][b] the CRC of
 * byte b followed by k zero bytes, so that eight bytes are folded in with eight lookups.
 */
constexpr CrcTables
makeCrcTables ()
{
  CrcTables tables{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int bit = 0; bit < 8; ++bit)
      c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    tables[0][i] = c;
  }
  for (std::size_t k = 1; k < tables.size (); ++k)
    for (std::uint32_t i = 0; i < 256; ++i)
      tables[k][i] = (tables[k - 1][i] >> 8) ^ tables[0][tables[k - 1][i] & 0xFFu];
  return tables;
}

constexpr CrcTables kCrcTables = makeCrcTables ();

/** \brief Four bytes as a little-endian word, whatever the machine's byte order. */
std::uint32_t
littleEndianWord (const unsigned char* p)
{
  return std::uint32_t (p[0]) | std::uint32_t (p[1]) << 8 | std::uint32_t (p[2]) << 16 | std::uint32_t (p[3]) << 24;
}

}  // namespace

std::uint32_t
crc32 (const char* data, std::size_t size, std::uint32_t previous)
{
  const auto& t = kCrcTables;
  const auto* p = reinterpret_cast<const unsigned char*> (data);
  std::uint32_t crc = previous ^ 0xFFFFFFFFu;
  // A model file is megabytes: a byte at a time, its checksum took longer than its parsing.
  for (; size >= 8; p += 8, size -= 8) {
    const std::uint32_t low = crc ^ littleEndianWord (p), high = littleEndianWord (p + 4);
    crc = t[7][low & 0xFFu] ^ t[6][(low >> 8) & 0xFFu] ^ t[5][(low >> 16) & 0xFFu] ^ t[4][low >> 24] ^
          t[3][high & 0xFFu] ^ t[2][(high >> 8) & 0xFFu] ^ t[1][(high >> 16) & 0xFFu] ^ t[0][high >> 24];
  }
  for (; size > 0; ++p, --size)
    crc = t[0][(crc ^ *p) & 0xFFu] ^ (crc >> 8);
  return crc ^ 0xFFFFFFFFu;
}

}  // namespace symmatch
}  // namespace pcl
