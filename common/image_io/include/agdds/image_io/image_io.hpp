#pragma once
// PNG output for people to look at: colour images, depth as a colour map (black = no return),
// the target mask as a tint over the colour image, and several images side by side. Also metric
// depth for other tools: millimetres in a 16-bit single-channel PNG.
// All buffers are row-major; functions throw std::runtime_error when a file cannot be written.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace agdds::image_io {

/// An 8-bit RGB image (3 bytes per pixel).
struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

void write_png(const std::string& path, const RgbImage& image);

/// A 16-bit single-channel (grey) PNG of `values` (row-major, width * height), e.g. depth in mm:
/// OpenCV reads it back with IMREAD_UNCHANGED as CV_16UC1 with the same values.
void write_png16(const std::string& path, int width, int height, const std::vector<std::uint16_t>& values);
/// Depth in metres as whole millimetres for write_png16: 0 (no return, or not > 0) stays 0, any
/// return is at least 1 mm (so it never reads as "no depth"), rounded to the nearest mm, and
/// clamped at 65535 (65.535 m).
std::vector<std::uint16_t> depth_to_mm(int width, int height, const float* depth_m);

/// Float values in [0, 1] (clamped) as 8-bit: `channels` 3 is interleaved rgb, 1 is grey.
RgbImage from_unit_floats(int width, int height, const float* values, int channels);
/// The range colorize_depth uses by default: the 2nd and 98th percentiles of the valid (> 0)
/// depths, at least 1 mm wide; (0, 0.001) when none is valid. Pass it to colour several depth
/// images on one scale.
std::pair<float, float> depth_display_range(int width, int height, const float* depth_m);
/// Depth in metres coloured with the turbo map between min_m and max_m (both 0:
/// depth_display_range); pixels with depth 0 are black.
/// Near is warm (dark red), far is cold (dark blue): the one depth colour map of every tool.
RgbImage colorize_depth(int width, int height, const float* depth_m, float min_m = 0.f, float max_m = 0.f);
/// `depth` (a colorize_depth picture of the range min_m..max_m) with a legend strip below it: the
/// colour bar from near (left) to far (right), labelled with both depths in metres.
RgbImage with_depth_legend(const RgbImage& depth, float min_m, float max_m);

/// The colour image with everything outside the mask (value 0) dimmed and the mask outlined.
RgbImage overlay_mask(int width, int height, const std::uint8_t* rgb, const std::uint8_t* mask);

/// Images side by side (scaled to the first one's height), with a label drawn on each.
RgbImage hstack(const std::vector<RgbImage>& images, const std::vector<std::string>& labels = {});

/// Images stacked vertically (scaled to the first one's width).
RgbImage vstack(const std::vector<RgbImage>& images);

}  // namespace agdds::image_io
