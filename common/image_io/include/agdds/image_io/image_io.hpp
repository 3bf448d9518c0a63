#pragma once
// PNG output for people to look at: colour images, depth as a colour map (black = no return),
// the target mask as a tint over the colour image, and several images side by side.
// All buffers are row-major; functions throw std::runtime_error when a file cannot be written.

#include <cstdint>
#include <string>
#include <vector>

namespace agdds::image_io {

/// An 8-bit RGB image (3 bytes per pixel).
struct RgbImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

void write_png(const std::string& path, const RgbImage& image);

/// Depth in metres coloured with the turbo map between min_m and max_m (both 0: the 2nd and 98th
/// percentiles of valid pixels); pixels with depth 0 are black.
RgbImage colorize_depth(int width, int height, const float* depth_m, float min_m = 0.f, float max_m = 0.f);

/// The colour image with everything outside the mask (value 0) dimmed and the mask outlined.
RgbImage overlay_mask(int width, int height, const std::uint8_t* rgb, const std::uint8_t* mask);

/// Images side by side (scaled to the first one's height), with a label drawn on each.
RgbImage hstack(const std::vector<RgbImage>& images, const std::vector<std::string>& labels = {});

/// Images stacked vertically (scaled to the first one's width).
RgbImage vstack(const std::vector<RgbImage>& images);

}  // namespace agdds::image_io
