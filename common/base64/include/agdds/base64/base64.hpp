#pragma once
// Base64 (RFC 4648 alphabet, '=' padding, no line breaks) for bytes carried in JSON text.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace agdds::base64 {

std::string encode(const std::uint8_t* data, std::size_t size);
inline std::string encode(const std::vector<std::uint8_t>& bytes) { return encode(bytes.data(), bytes.size()); }
/// Throws std::runtime_error on a length that is not a multiple of 4 or a character outside the alphabet.
std::vector<std::uint8_t> decode(const std::string& text);

}  // namespace agdds::base64
