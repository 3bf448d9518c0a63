#include "agdds/frames/map_pictures.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace agdds::frames {
namespace {

image_io::RgbImage target_picture(const std::vector<float>& rgb, const std::vector<float>& target, int w, int h) {
  const image_io::RgbImage base = image_io::from_unit_floats(w, h, rgb.data(), 3);
  std::vector<std::uint8_t> mask(target.size());
  for (std::size_t i = 0; i < target.size(); ++i) mask[i] = target[i] > 0.5f;
  return image_io::overlay_mask(w, h, base.rgb.data(), mask.data());
}

}  // namespace

image_io::RgbImage camera_vs_map_row(const TrainingFrame& observed, const splat::RenderImages& rendered,
                                     const std::string& label) {
  const int w = observed.camera.width, h = observed.camera.height;
  if (rendered.width != w || rendered.height != h)
    throw std::invalid_argument("camera_vs_map_row: the render is not of the observed camera's size");
  // Both depths on the observed frame's range, so equal colours mean equal depths.
  const auto [lo, hi] = image_io::depth_display_range(w, h, observed.depth_m.data());
  std::vector<float> map_depth = rendered.depth_m;
  for (std::size_t i = 0; i < map_depth.size(); ++i)
    if (rendered.alpha[i] < 0.5f) map_depth[i] = 0.f;  // what the map does not cover shows as black
  return image_io::hstack({image_io::from_unit_floats(w, h, observed.rgb.data(), 3),
                           image_io::from_unit_floats(w, h, rendered.rgb.data(), 3),
                           image_io::colorize_depth(w, h, observed.depth_m.data(), lo, hi),
                           image_io::colorize_depth(w, h, map_depth.data(), lo, hi),
                           target_picture(observed.rgb, observed.target_mask, w, h),
                           target_picture(rendered.rgb, rendered.target, w, h)},
                          {label + " camera", "map render", "camera depth", "map depth", "target mask", "map target"});
}

}  // namespace agdds::frames
