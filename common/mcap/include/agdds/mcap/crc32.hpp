#pragma once
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, as zlib's crc32), the checksum MCAP uses
// for chunks, the data section and the summary.

#include <cstddef>
#include <cstdint>

namespace agdds::mcap {

/// Continues a CRC over `size` more bytes: crc32_update(crc32_update(0, a), b) == crc of a+b.
/// Start with 0.
uint32_t crc32_update(uint32_t crc, const uint8_t* data, size_t size);

/// CRC-32 of one buffer.
inline uint32_t crc32(const uint8_t* data, size_t size) { return crc32_update(0, data, size); }

}  // namespace agdds::mcap
