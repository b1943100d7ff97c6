#pragma once

#include <cstddef>
#include <cstdint>

namespace pcl {
namespace symmatch {

/** \brief CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), the checksum of zlib, PNG
 * and gzip. Chains like zlib's: crc32 (b, nb, crc32 (a, na)) is the checksum of a then b.
 */
std::uint32_t
crc32 (const char* data, std::size_t size, std::uint32_t previous = 0);

}  // namespace symmatch
}  // namespace pcl
