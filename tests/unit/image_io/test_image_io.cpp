// image_io's pixel conversions: unit floats to 8-bit (clamped, grey replicated) and the default
// depth display range shared by colorize_depth.
#include <gtest/gtest.h>

#include <vector>

#include "agdds/image_io/image_io.hpp"

namespace agdds::image_io {
namespace {

TEST(FromUnitFloats, ClampsRoundsAndReplicatesGrey) {
  const std::vector<float> rgb = {0.0f, 0.5f, 1.0f, -0.2f, 1.7f, 0.25f};
  const RgbImage a = from_unit_floats(2, 1, rgb.data(), 3);
  EXPECT_EQ(a.rgb, (std::vector<std::uint8_t>{0, 128, 255, 0, 255, 64}));
  const std::vector<float> grey = {0.2f, 2.0f};
  const RgbImage b = from_unit_floats(2, 1, grey.data(), 1);
  EXPECT_EQ(b.rgb, (std::vector<std::uint8_t>{51, 51, 51, 255, 255, 255}));
  EXPECT_THROW(from_unit_floats(2, 1, grey.data(), 2), std::invalid_argument);
}

TEST(DepthDisplayRange, PercentilesOfValidDepthsAndAMinimumWidth) {
  std::vector<float> depth(100);
  for (int i = 0; i < 100; ++i) depth[static_cast<size_t>(i)] = i < 50 ? 0.0f : 1.0f + 0.01f * (i - 50);
  const auto [lo, hi] = depth_display_range(10, 10, depth.data());
  EXPECT_FLOAT_EQ(lo, 1.01f);  // 2nd percentile of the 50 valid values: index 1
  EXPECT_FLOAT_EQ(hi, 1.49f);  // 98th: index 49
  const std::vector<float> flat(4, 0.7f), none(4, 0.0f);
  EXPECT_FLOAT_EQ(depth_display_range(2, 2, flat.data()).second, 0.7f + 1e-3f);
  EXPECT_FLOAT_EQ(depth_display_range(2, 2, none.data()).first, 0.0f);
  // colorize_depth's default is that range: same picture as with the range passed explicitly.
  EXPECT_EQ(colorize_depth(10, 10, depth.data()).rgb, colorize_depth(10, 10, depth.data(), lo, hi).rgb);
  EXPECT_EQ(colorize_depth(10, 10, depth.data()).rgb[0], 0);  // no return: black
}

}  // namespace
}  // namespace agdds::image_io
