#pragma once
// Little-endian encoding of MCAP's primitive fields (integers, strings, byte arrays, maps) into a
// growing buffer, and bounds-checked decoding from a byte range.

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace agdds::mcap {

/// Appends MCAP fields to `out`.
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<uint8_t>& out) : out_(out) {}
  void u8(uint8_t v) { out_.push_back(v); }
  void u16(uint16_t v) { le(v, 2); }
  void u32(uint32_t v) { le(v, 4); }
  void u64(uint64_t v) { le(v, 8); }
  void raw(const uint8_t* data, size_t size) { out_.insert(out_.end(), data, data + size); }
  /// uint32 length prefix, then the bytes.
  void string(const std::string& s);
  /// uint32 length prefix, then the bytes.
  void bytes32(const std::vector<uint8_t>& b);
  /// Map<string, string>: uint32 byte length of the entries, then key/value strings.
  void string_map(const std::map<std::string, std::string>& m);
  /// Map<uint16, uint64>.
  void u16_u64_map(const std::map<uint16_t, uint64_t>& m);
  /// Overwrites 8 bytes at `pos` (a length patched after its body was written).
  void patch_u64(size_t pos, uint64_t v);
  size_t size() const { return out_.size(); }

 private:
  void le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
  std::vector<uint8_t>& out_;
};

/// Reads MCAP fields from [data, data + size). Every read past the end throws McapError naming
/// `what` (the record being decoded), so malformed input never reads out of bounds.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size, std::string what) : p_(data), end_(data + size), what_(std::move(what)) {}
  uint8_t u8();
  uint16_t u16() { return static_cast<uint16_t>(le(2)); }
  uint32_t u32() { return static_cast<uint32_t>(le(4)); }
  uint64_t u64() { return le(8); }
  std::string string();
  std::vector<uint8_t> bytes32();
  std::map<std::string, std::string> string_map();
  std::map<uint16_t, uint64_t> u16_u64_map();
  /// A pointer to the next `n` bytes, which are then skipped.
  const uint8_t* take(uint64_t n);
  size_t remaining() const { return static_cast<size_t>(end_ - p_); }
  const uint8_t* position() const { return p_; }

 private:
  uint64_t le(int n);
  [[noreturn]] void fail(uint64_t wanted) const;
  const uint8_t* p_;
  const uint8_t* end_;
  std::string what_;
};

}  // namespace agdds::mcap
