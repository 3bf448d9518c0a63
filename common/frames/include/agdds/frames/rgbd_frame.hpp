#pragma once
// An 8-bit RGB-D camera frame as a sensor (arm_sim's renderer) produces it, before conversion to a
// message (msg_convert::to_frame_msg) or to training images (msg_convert::to_training_frame).

#include <cstdint>
#include <vector>

namespace agdds::frames {

/// Instance id of the robot's own body in RgbdFrame::instance and in the message (idl/camera.idl).
inline constexpr std::uint16_t kRobotInstanceId = 2;

struct RgbdFrame {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;      ///< row-major, 3 bytes per pixel
  std::vector<float> depth_m;         ///< z along the optical axis; 0 = no return
  std::vector<std::uint16_t> instance;
  std::vector<std::uint8_t> target_mask;  ///< 255 where instance == the target's id, else 0
  /// Fraction of pixels with a depth return.
  double valid_depth_ratio() const;
};

}  // namespace agdds::frames
