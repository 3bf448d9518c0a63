#include "agdds/base64/base64.hpp"

#include <stdexcept>

namespace agdds::base64 {

namespace {
constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
}

std::string encode(const std::uint8_t* data, std::size_t size) {
  std::string out;
  out.reserve(4 * ((size + 2) / 3));
  for (std::size_t i = 0; i < size; i += 3) {
    const std::uint32_t b = (data[i] << 16) | (i + 1 < size ? data[i + 1] << 8 : 0) | (i + 2 < size ? data[i + 2] : 0);
    out += kAlphabet[(b >> 18) & 63];
    out += kAlphabet[(b >> 12) & 63];
    out += i + 1 < size ? kAlphabet[(b >> 6) & 63] : '=';
    out += i + 2 < size ? kAlphabet[b & 63] : '=';
  }
  return out;
}

std::vector<std::uint8_t> decode(const std::string& text) {
  if (text.size() % 4 != 0) throw std::runtime_error("base64: length is not a multiple of 4");
  auto value = [](char c) -> int {
    if (c >= 'A' && c <= 'Z') return c - 'A';
    if (c >= 'a' && c <= 'z') return c - 'a' + 26;
    if (c >= '0' && c <= '9') return c - '0' + 52;
    if (c == '+') return 62;
    if (c == '/') return 63;
    throw std::runtime_error(std::string("base64: bad character '") + c + "'");
  };
  std::vector<std::uint8_t> out;
  out.reserve(text.size() / 4 * 3);
  for (std::size_t i = 0; i < text.size(); i += 4) {
    const int pad = (text[i + 3] == '=') + (text[i + 2] == '=');
    const std::uint32_t b = (value(text[i]) << 18) | (value(text[i + 1]) << 12) |
                            (pad >= 2 ? 0 : value(text[i + 2]) << 6) | (pad >= 1 ? 0 : value(text[i + 3]));
    out.push_back(static_cast<std::uint8_t>(b >> 16));
    if (pad < 2) out.push_back(static_cast<std::uint8_t>((b >> 8) & 0xff));
    if (pad < 1) out.push_back(static_cast<std::uint8_t>(b & 0xff));
  }
  return out;
}

}  // namespace agdds::base64
