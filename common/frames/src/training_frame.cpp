#include "agdds/frames/training_frame.hpp"

#include <cmath>
#include <algorithm>
#include <cstddef>
#include <limits>
#include <stdexcept>

namespace agdds::frames {

TrainingFrame TrainingFrame::blank(const camera::PinholeCamera& camera, const geometry::Pose& world_T_camera) {
  TrainingFrame f;
  f.camera = camera;
  f.world_T_camera = world_T_camera;
  const std::size_t n = static_cast<std::size_t>(camera.width > 0 ? camera.width : 0) *
                        static_cast<std::size_t>(camera.height > 0 ? camera.height : 0);
  f.rgb.assign(3 * n, 0.0f);
  f.depth_m.assign(n, 0.0f);
  f.target_mask.assign(n, 0.0f);
  return f;
}

std::string TrainingFrame::validate() const {
  const std::string cam = camera.validate();
  if (!cam.empty()) return "camera: " + cam;
  if (!world_T_camera.matrix().allFinite()) return "world_T_camera is not finite";
  const std::size_t n = static_cast<std::size_t>(camera.width) * static_cast<std::size_t>(camera.height);
  if (rgb.size() != 3 * n) return "rgb has " + std::to_string(rgb.size()) + " values, expected 3 x " + std::to_string(n);
  if (depth_m.size() != n) return "depth_m has " + std::to_string(depth_m.size()) + " values, expected " + std::to_string(n);
  if (target_mask.size() != n)
    return "target_mask has " + std::to_string(target_mask.size()) + " values, expected " + std::to_string(n);
  if (!ignore_mask.empty() && ignore_mask.size() != n)
    return "ignore_mask has " + std::to_string(ignore_mask.size()) + " values, expected 0 or " + std::to_string(n);
  for (std::size_t i = 0; i < ignore_mask.size(); ++i)
    if (ignore_mask[i] != 0 && is_valid_depth(depth_m[i]))
      return "pixel " + std::to_string(i) + " is ignored but has a depth return";
  for (std::size_t i = 0; i < rgb.size(); ++i)
    if (!(rgb[i] >= 0.0f && rgb[i] <= 1.0f)) return "rgb value " + std::to_string(i) + " is outside [0, 1] or not finite";
  for (std::size_t i = 0; i < n; ++i)
    if (!(target_mask[i] >= 0.0f && target_mask[i] <= 1.0f))
      return "target_mask value " + std::to_string(i) + " is outside [0, 1] or not finite";
  return {};
}

TrainingFrame downsample_frame(const TrainingFrame& frame, int factor, double max_depth_spread_m) {
  if (const std::string why = frame.validate(); !why.empty()) throw std::invalid_argument("downsample_frame: " + why);
  if (factor < 1) throw std::invalid_argument("downsample_frame: factor must be >= 1");
  if (!(max_depth_spread_m >= 0.0)) throw std::invalid_argument("downsample_frame: max_depth_spread_m must be >= 0");
  if (factor == 1) return frame;
  const int w0 = frame.camera.width, w = frame.camera.width / factor, h = frame.camera.height / factor;
  if (w < 1 || h < 1) throw std::invalid_argument("downsample_frame: factor " + std::to_string(factor) + " leaves no pixel");
  camera::PinholeCamera cam = frame.camera;
  cam.width = w;
  cam.height = h;
  // Pixel centres: old continuous coordinate u maps to u / factor, so the intrinsics scale alike.
  cam.fx /= factor;
  cam.fy /= factor;
  cam.cx /= factor;
  cam.cy /= factor;
  TrainingFrame out = TrainingFrame::blank(cam, frame.world_T_camera);
  if (!frame.ignore_mask.empty()) out.ignore_mask.assign(static_cast<std::size_t>(w) * h, 0);
  const double inv_area = 1.0 / (factor * factor);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const std::size_t o = static_cast<std::size_t>(r) * w + c;
      double rgb[3] = {0, 0, 0}, mask = 0, depth_sum = 0;
      float dmin = 0, dmax = 0;
      int returns = 0;
      bool ignored = false;
      for (int dr = 0; dr < factor; ++dr) {
        for (int dc = 0; dc < factor; ++dc) {
          const std::size_t i = static_cast<std::size_t>(r * factor + dr) * w0 + (c * factor + dc);
          for (int k = 0; k < 3; ++k) rgb[k] += frame.rgb[3 * i + k];
          mask += frame.target_mask[i];
          ignored = ignored || (!frame.ignore_mask.empty() && frame.ignore_mask[i] != 0);
          const float d = frame.depth_m[i];
          if (!is_valid_depth(d)) continue;
          dmin = returns == 0 ? d : std::min(dmin, d);
          dmax = returns == 0 ? d : std::max(dmax, d);
          depth_sum += d;
          ++returns;
        }
      }
      if (ignored) {
        out.ignore_mask[o] = 1;
        continue;  // blank: black, no return, mask 0
      }
      for (int k = 0; k < 3; ++k) out.rgb[3 * o + k] = static_cast<float>(std::min(1.0, rgb[k] * inv_area));
      out.target_mask[o] = static_cast<float>(std::min(1.0, mask * inv_area));
      if (returns == factor * factor && dmax - dmin <= max_depth_spread_m)
        out.depth_m[o] = static_cast<float>(depth_sum / returns);
    }
  }
  return out;
}

double rgb_psnr(const std::vector<float>& rendered, const std::vector<float>& observed) {
  if (rendered.empty() || rendered.size() != observed.size())
    throw std::invalid_argument("rgb_psnr: images must have the same, non-zero size");
  double se = 0.0;
  for (std::size_t i = 0; i < rendered.size(); ++i) {
    const double d = static_cast<double>(rendered[i]) - static_cast<double>(observed[i]);
    se += d * d;
  }
  const double mse = se / static_cast<double>(rendered.size());
  if (mse == 0.0) return std::numeric_limits<double>::infinity();
  return -10.0 * std::log10(mse);
}

}  // namespace agdds::frames
