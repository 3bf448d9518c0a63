#pragma once
// One observed RGB-D view as training and map checks consume it (mapping trains on it; the
// orchestrator and tools compare maps with it): float images in the layout of splat::RenderImages
// (row-major, pixel (col, row) at index row * width + col), plus the camera and its pose.
// Conversion from an RgbdFrame message: msg_convert::to_training_frame (frame_convert.hpp).

#include <cstdint>
#include <string>
#include <vector>

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/geometry/se3.hpp"

namespace agdds::frames {

struct TrainingFrame {
  camera::PinholeCamera camera;    ///< intrinsics; width x height is the size of every image below
  geometry::Pose world_T_camera;   ///< OpenCV optical frame of the camera in the world
  std::vector<float> rgb;          ///< 3 interleaved values per pixel, each in [0, 1]
  std::vector<float> depth_m;      ///< z along the optical axis, metres; <= 0 or non-finite = no return
  std::vector<float> target_mask;  ///< per pixel in [0, 1]: 1 = target object, 0 = not
  /// Empty, or one value per pixel: non-zero = the pixel carries no observation of the scene (the
  /// robot's own body, say) and contributes nothing to the loss; its depth must be "no return".
  std::vector<std::uint8_t> ignore_mask;

  /// A frame of the camera's size with black rgb, no depth returns and an all-zero mask.
  static TrainingFrame blank(const camera::PinholeCamera& camera, const geometry::Pose& world_T_camera);

  /// Empty string when the frame is usable (valid camera, finite pose, image sizes match the
  /// camera, rgb and mask finite and in [0, 1]); otherwise the reason it is not.
  std::string validate() const;
};

/// True when an observed depth value counts as a return (finite and > 0).
inline bool is_valid_depth(float depth_m) { return depth_m > 0.0f && depth_m <= 3.0e38f; }

/// The frame at 1/factor of its resolution (width and height divided by factor, rounded down;
/// the camera scaled so each new pixel covers a factor x factor block of old pixels):
///   rgb and target mask: block means; ignore: a block with any ignored pixel is ignored (its rgb
///   and mask are then 0); depth: the mean of the block when every pixel has a return and the
///   returns lie within max_depth_spread_m of each other, else no return (a block across a depth
///   edge has no single depth; averaging would invent a point between the surfaces).
/// factor 1 returns the frame unchanged. Preconditions (throw std::invalid_argument): frame.validate()
/// is empty, factor >= 1, the result is at least 1 x 1, max_depth_spread_m >= 0.
TrainingFrame downsample_frame(const TrainingFrame& frame, int factor, double max_depth_spread_m = 0.02);

/// Peak signal-to-noise ratio in dB of `rendered` rgb against `observed` rgb (peak 1, mean squared
/// error over pixels and channels; +infinity when identical). Precondition (throws
/// std::invalid_argument): same, non-zero size.
double rgb_psnr(const std::vector<float>& rendered, const std::vector<float>& observed);

}  // namespace agdds::frames
