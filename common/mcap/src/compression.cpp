#include "agdds/mcap/compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <string>

namespace agdds::mcap {

std::string compression_name(Compression c) {
  switch (c) {
    case Compression::kZstd: return "zstd";
    case Compression::kLz4: return "lz4";
    case Compression::kNone: break;
  }
  return "";
}

Compression parse_compression(const std::string& name) {
  if (name.empty() || name == "none") return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  throw McapError("mcap: unknown compression '" + name + "' (expected none, zstd or lz4)");
}

std::vector<uint8_t> compress(Compression c, const uint8_t* data, size_t size) {
  std::vector<uint8_t> out;
  if (c == Compression::kNone) {
    out.assign(data, data + size);
  } else if (c == Compression::kZstd) {
    out.resize(ZSTD_compressBound(size));
    // Level 1: the recorder must keep up with camera-rate data; higher levels cost several times
    // the CPU for a few percent.
    const size_t n = ZSTD_compress(out.data(), out.size(), data, size, 1);
    if (ZSTD_isError(n)) throw McapError(std::string("mcap: zstd compression failed: ") + ZSTD_getErrorName(n));
    out.resize(n);
  } else {
    LZ4F_preferences_t prefs{};
    prefs.frameInfo.contentSize = size;
    out.resize(LZ4F_compressFrameBound(size, &prefs));
    const size_t n = LZ4F_compressFrame(out.data(), out.size(), data, size, &prefs);
    if (LZ4F_isError(n)) throw McapError(std::string("mcap: lz4 compression failed: ") + LZ4F_getErrorName(n));
    out.resize(n);
  }
  return out;
}

std::vector<uint8_t> decompress(Compression c, const uint8_t* data, size_t size, uint64_t uncompressed_size) {
  std::vector<uint8_t> out;
  if (c == Compression::kNone) {
    if (size != uncompressed_size)
      throw McapError("mcap: uncompressed chunk holds " + std::to_string(size) + " bytes, its header says " +
                      std::to_string(uncompressed_size));
    out.assign(data, data + size);
    return out;
  }
  if (uncompressed_size > (uint64_t(1) << 36)) throw McapError("mcap: implausible chunk size " + std::to_string(uncompressed_size));
  out.resize(uncompressed_size);
  if (c == Compression::kZstd) {
    const size_t n = ZSTD_decompress(out.data(), out.size(), data, size);
    if (ZSTD_isError(n)) throw McapError(std::string("mcap: corrupt zstd chunk: ") + ZSTD_getErrorName(n));
    if (n != uncompressed_size)
      throw McapError("mcap: zstd chunk decoded to " + std::to_string(n) + " bytes, expected " +
                      std::to_string(uncompressed_size));
    return out;
  }
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) throw McapError("mcap: lz4 context failed");
  size_t in_pos = 0, out_pos = 0, hint = 1;
  while (hint != 0 && in_pos < size) {
    size_t in_n = size - in_pos, out_n = out.size() - out_pos;
    hint = LZ4F_decompress(ctx, out.data() + out_pos, &out_n, data + in_pos, &in_n, nullptr);
    if (LZ4F_isError(hint)) {
      LZ4F_freeDecompressionContext(ctx);
      throw McapError(std::string("mcap: corrupt lz4 chunk: ") + LZ4F_getErrorName(hint));
    }
    in_pos += in_n;
    out_pos += out_n;
    if (in_n == 0 && out_n == 0) break;  // no progress: output full or input exhausted
  }
  LZ4F_freeDecompressionContext(ctx);
  if (hint != 0 || out_pos != uncompressed_size)
    throw McapError("mcap: lz4 chunk decoded to " + std::to_string(out_pos) + " bytes, expected " +
                    std::to_string(uncompressed_size));
  return out;
}

}  // namespace agdds::mcap
