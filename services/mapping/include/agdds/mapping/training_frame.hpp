#pragma once
// One observed RGB-D view as the mapping library consumes it: float images in the layout of
// splat::RenderImages (row-major, pixel (col, row) at index row * width + col), plus the camera and
// its pose. Conversion from the 8-bit images of a sensor is the caller's (divide by 255).

#include <string>
#include <vector>

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/geometry/se3.hpp"

namespace agdds::mapping {

struct TrainingFrame {
  camera::PinholeCamera camera;    ///< intrinsics; width x height is the size of every image below
  geometry::Pose world_T_camera;   ///< OpenCV optical frame of the camera in the world
  std::vector<float> rgb;          ///< 3 interleaved values per pixel, each in [0, 1]
  std::vector<float> depth_m;      ///< z along the optical axis, metres; <= 0 or non-finite = no return
  std::vector<float> target_mask;  ///< per pixel in [0, 1]: 1 = target object, 0 = not

  /// A frame of the camera's size with black rgb, no depth returns and an all-zero mask.
  static TrainingFrame blank(const camera::PinholeCamera& camera, const geometry::Pose& world_T_camera);

  /// Empty string when the frame is usable (valid camera, finite pose, image sizes match the
  /// camera, rgb and mask finite and in [0, 1]); otherwise the reason it is not.
  std::string validate() const;
};

/// True when an observed depth value counts as a return (finite and > 0).
inline bool is_valid_depth(float depth_m) { return depth_m > 0.0f && depth_m <= 3.0e38f; }

}  // namespace agdds::mapping
