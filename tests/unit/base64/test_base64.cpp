// Base64: round trip of every length modulo 3, a known vector, bad text refused.
#include <gtest/gtest.h>

#include <stdexcept>

#include "agdds/base64/base64.hpp"

namespace agdds::base64 {
namespace {

TEST(Base64, RoundTripsEveryLengthAndRejectsBadText) {
  EXPECT_EQ(encode(nullptr, 0), "");
  EXPECT_TRUE(decode("").empty());
  std::vector<std::uint8_t> bytes;
  for (std::size_t n = 1; n < 10; ++n) {
    bytes.push_back(static_cast<std::uint8_t>(37 * n + 250));
    const std::string text = encode(bytes.data(), n);
    EXPECT_EQ(text.size() % 4, 0u);
    EXPECT_EQ(decode(text), bytes) << "n = " << n;
  }
  EXPECT_EQ(encode(reinterpret_cast<const std::uint8_t*>("Man"), 3), "TWFu");
  EXPECT_THROW(decode("abc"), std::runtime_error);
  EXPECT_THROW(decode("ab!d"), std::runtime_error);
}

}  // namespace
}  // namespace agdds::base64
