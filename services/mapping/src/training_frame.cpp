#include "agdds/mapping/training_frame.hpp"

#include <cmath>
#include <cstddef>

namespace agdds::mapping {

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
  for (std::size_t i = 0; i < rgb.size(); ++i)
    if (!(rgb[i] >= 0.0f && rgb[i] <= 1.0f)) return "rgb value " + std::to_string(i) + " is outside [0, 1] or not finite";
  for (std::size_t i = 0; i < n; ++i)
    if (!(target_mask[i] >= 0.0f && target_mask[i] <= 1.0f))
      return "target_mask value " + std::to_string(i) + " is outside [0, 1] or not finite";
  return {};
}

}  // namespace agdds::mapping
