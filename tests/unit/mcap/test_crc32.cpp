// CRC-32 as MCAP uses it (zlib's): known check values, and incremental use equals one pass.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "agdds/mcap/crc32.hpp"

namespace agdds::mcap {
namespace {

TEST(Crc32, MatchesTheStandardCheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32(reinterpret_cast<const uint8_t*>(s.data()), s.size()), 0xCBF43926u);
  EXPECT_EQ(crc32(nullptr, 0), 0u);
}

TEST(Crc32, IncrementalUpdateEqualsOnePass) {
  std::vector<uint8_t> v(1000);
  for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<uint8_t>(i * 7 + 3);
  const uint32_t whole = crc32(v.data(), v.size());
  for (size_t cut : {0u, 1u, 7u, 8u, 13u, 999u}) {
    EXPECT_EQ(crc32_update(crc32(v.data(), cut), v.data() + cut, v.size() - cut), whole) << "cut " << cut;
  }
}

}  // namespace
}  // namespace agdds::mcap
