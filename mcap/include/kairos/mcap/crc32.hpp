// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, as in zlib and the MCAP
// specification), incremental: crc = crc32_update(crc, a); crc = crc32_update(crc, b).
#pragma once

#include <cstddef>
#include <cstdint>

namespace kairos::mcap {

// Start with crc = 0; the result after the last update is the CRC of all bytes.
std::uint32_t crc32_update(std::uint32_t crc, const void* data, std::size_t n);
inline std::uint32_t crc32(const void* data, std::size_t n) { return crc32_update(0, data, n); }

}  // namespace kairos::mcap
