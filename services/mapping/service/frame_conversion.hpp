#pragma once
// RgbdFrame messages (arm_sim's wrist camera) -> the TrainingFrame the mapping library trains on.

#include <string>
#include <variant>

#include "agdds/mapping/training_frame.hpp"
#include "agdds/msg/camera.h"

namespace agdds::mapping {

struct FrameConversionSettings {
  int downsample = 2;        ///< train at 1/downsample of the camera resolution (downsample_frame), >= 1
  bool ignore_robot = true;  ///< pixels of the robot's own body (instance id 2) carry no scene observation
};

/// The training frame, or the reason the message cannot be one (validate_rgbd_frame's reasons,
/// "the image is smaller than the downsampling factor", ...). RGB is divided by 255; the target mask
/// is 0/1; pixels without a depth return stay black with no return (the renderer's background);
/// robot pixels become ignored pixels (no return, no loss) when settings.ignore_robot.
std::variant<TrainingFrame, std::string> to_training_frame(const msg::RgbdFrame& frame,
                                                           const FrameConversionSettings& settings = {});

/// Instance id the arm_sim renderer gives the robot's own body (idl/camera.idl).
inline constexpr std::uint16_t kRobotInstanceId = 2;

}  // namespace agdds::mapping
