// image_io's pixel conversions: unit floats to 8-bit (clamped, grey replicated), the default
// depth display range shared by colorize_depth, and metric depth as a 16-bit PNG in millimetres
// (read back with OpenCV as another tool would).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <opencv2/imgcodecs.hpp>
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

// The one depth colour map of every tool: on a ramp from near to far, each nearer pixel is warmer
// (more red than blue) than a farther one; the legend is the same map from near (left) to far.
TEST(ColorizeDepth, NearIsWarmAndTheLegendRunsTheSameWay) {
  const int w = 64, h = 4;
  std::vector<float> ramp(static_cast<size_t>(w * h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) ramp[static_cast<size_t>(y * w + x)] = 0.3f + 0.01f * static_cast<float>(x);
  const RgbImage img = colorize_depth(w, h, ramp.data(), 0.3f, 0.3f + 0.01f * (w - 1));
  // Warm to cold is the hue from red (0 deg) through yellow, green and cyan to blue (240 deg).
  auto hue = [](const RgbImage& im, int x, int y) {
    const size_t i = 3 * static_cast<size_t>(y * im.width + x);
    const double r = im.rgb[i], g = im.rgb[i + 1], b = im.rgb[i + 2];
    const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), c = mx - mn;
    if (c <= 0) return 0.0;
    const double hh = mx == r ? std::fmod((g - b) / c + 6.0, 6.0) : mx == g ? (b - r) / c + 2.0 : (r - g) / c + 4.0;
    return 60.0 * hh;
  };
  EXPECT_LT(hue(img, 0, 1), 20.0) << "the nearest pixels are red";
  EXPECT_GT(hue(img, w - 1, 1), 220.0) << "the farthest are blue";
  for (int x = 4; x < w; x += 4) EXPECT_GT(hue(img, x, 1), hue(img, x - 4, 1)) << "x " << x << ": farther must be colder";

  const RgbImage legend = with_depth_legend(img, 0.3f, 0.93f);
  EXPECT_EQ(legend.width, w);
  EXPECT_GT(legend.height, h) << "a strip below the picture";
  EXPECT_EQ(std::vector<std::uint8_t>(legend.rgb.begin(), legend.rgb.begin() + 3 * w * h), img.rgb) << "picture unchanged";
  EXPECT_LT(hue(legend, 0, h), 20.0) << "the bar starts near (warm) on the left";
  EXPECT_GT(hue(legend, w - 1, h), 220.0) << "and ends far (cold) on the right";
}

TEST(DepthToMm, RoundsToMillimetresKeepsNoReturnAndClamps) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> d = {0.f, 0.0004f, 0.5004f, 0.5006f, 1.2345f, 65.535f, 70.f, -1.f, nan};
  EXPECT_EQ(depth_to_mm(9, 1, d.data()),
            (std::vector<std::uint16_t>{0, 1, 500, 501, 1235, 65535, 65535, 0, 0}))
      << "0 / negative / NaN are no depth; a return is at least 1 mm; above 65.535 m clamps";
}

TEST(WritePng16, OpenCvReadsBackTheSameSixteenBitValues) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("agdds_image_io_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const int w = 5, h = 3;
  std::vector<std::uint16_t> v(static_cast<size_t>(w * h));
  for (size_t i = 0; i < v.size(); ++i) v[i] = static_cast<std::uint16_t>(i * 4681);  // up to 65534
  v[1] = 65535;
  const std::string path = (dir / "depth_mm.png").string();
  write_png16(path, w, h, v);
  const cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.type(), CV_16UC1) << "one 16-bit channel";
  ASSERT_EQ(m.cols, w);
  ASSERT_EQ(m.rows, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) EXPECT_EQ(m.at<std::uint16_t>(y, x), v[static_cast<size_t>(y * w + x)]) << x << "," << y;
  EXPECT_THROW(write_png16(path, w, h, std::vector<std::uint16_t>(3)), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace agdds::image_io
