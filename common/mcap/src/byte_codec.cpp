#include "agdds/mcap/byte_codec.hpp"

#include "agdds/mcap/records.hpp"

namespace agdds::mcap {

void ByteWriter::string(const std::string& s) {
  u32(static_cast<uint32_t>(s.size()));
  raw(reinterpret_cast<const uint8_t*>(s.data()), s.size());
}

void ByteWriter::bytes32(const std::vector<uint8_t>& b) {
  u32(static_cast<uint32_t>(b.size()));
  raw(b.data(), b.size());
}

void ByteWriter::string_map(const std::map<std::string, std::string>& m) {
  uint32_t len = 0;
  for (const auto& [k, v] : m) len += static_cast<uint32_t>(8 + k.size() + v.size());
  u32(len);
  for (const auto& [k, v] : m) {
    string(k);
    string(v);
  }
}

void ByteWriter::u16_u64_map(const std::map<uint16_t, uint64_t>& m) {
  u32(static_cast<uint32_t>(m.size() * 10));
  for (const auto& [k, v] : m) {
    u16(k);
    u64(v);
  }
}

void ByteWriter::patch_u64(size_t pos, uint64_t v) {
  for (int i = 0; i < 8; ++i) out_[pos + i] = static_cast<uint8_t>(v >> (8 * i));
}

void ByteReader::fail(uint64_t wanted) const {
  throw McapError("mcap: " + what_ + " is truncated or malformed (needs " + std::to_string(wanted) +
                  " more bytes, " + std::to_string(remaining()) + " left)");
}

uint64_t ByteReader::le(int n) {
  if (remaining() < static_cast<size_t>(n)) fail(n);
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= uint64_t(p_[i]) << (8 * i);
  p_ += n;
  return v;
}

uint8_t ByteReader::u8() { return static_cast<uint8_t>(le(1)); }

const uint8_t* ByteReader::take(uint64_t n) {
  if (remaining() < n) fail(n);
  const uint8_t* p = p_;
  p_ += n;
  return p;
}

std::string ByteReader::string() {
  const uint32_t n = u32();
  const uint8_t* p = take(n);
  return std::string(reinterpret_cast<const char*>(p), n);
}

std::vector<uint8_t> ByteReader::bytes32() {
  const uint32_t n = u32();
  const uint8_t* p = take(n);
  return std::vector<uint8_t>(p, p + n);
}

std::map<std::string, std::string> ByteReader::string_map() {
  const uint32_t n = u32();
  ByteReader sub(take(n), n, what_ + " map");
  std::map<std::string, std::string> m;
  while (sub.remaining() > 0) {
    std::string k = sub.string();
    m[k] = sub.string();
  }
  return m;
}

std::map<uint16_t, uint64_t> ByteReader::u16_u64_map() {
  const uint32_t n = u32();
  ByteReader sub(take(n), n, what_ + " map");
  std::map<uint16_t, uint64_t> m;
  while (sub.remaining() > 0) {
    const uint16_t k = sub.u16();
    m[k] = sub.u64();
  }
  return m;
}

}  // namespace agdds::mcap
