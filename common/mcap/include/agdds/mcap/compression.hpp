#pragma once
// Chunk compression with zstd and lz4 (frame format), as MCAP names them "zstd" and "lz4".

#include <cstddef>
#include <cstdint>
#include <vector>

#include "agdds/mcap/records.hpp"

namespace agdds::mcap {

/// Compresses `size` bytes with `c` (kNone copies them). Throws McapError if the codec fails.
std::vector<uint8_t> compress(Compression c, const uint8_t* data, size_t size);

/// Decompresses into exactly `uncompressed_size` bytes; throws McapError when the data is
/// corrupt or does not decode to that size.
std::vector<uint8_t> decompress(Compression c, const uint8_t* data, size_t size, uint64_t uncompressed_size);

}  // namespace agdds::mcap
