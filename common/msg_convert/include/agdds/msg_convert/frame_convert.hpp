#pragma once
// RgbdFrame messages <-> camera frames: what a camera service publishes (to_frame_msg) and what a
// consumer trains on or compares maps with (to_training_frame).

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/expected/expected.hpp"
#include "agdds/frames/rgbd_frame.hpp"
#include "agdds/frames/training_frame.hpp"
#include "agdds/geometry/se3.hpp"
#include "agdds/msg/camera.h"

namespace agdds::msg_convert {

/// The RgbdFrame message of a rendered frame (target mask as 0/1, instance ids as rendered). The
/// header's frame_id is "world"; stamp, seq, episode and view ids are the publisher's to set.
msg::RgbdFrame to_frame_msg(const frames::RgbdFrame& frame, const camera::PinholeCamera& camera,
                            const geometry::Pose& world_T_camera);

struct FrameConversionSettings {
  int downsample = 2;        ///< train at 1/downsample of the camera resolution (downsample_frame), >= 1
  bool ignore_robot = true;  ///< pixels of the robot's own body (frames::kRobotInstanceId) carry no observation
};

/// The training frame, or INVALID_ARGUMENT with the reason the message cannot be one
/// (validate_rgbd_frame's reasons, "the image is smaller than the downsampling factor", ...). RGB
/// is divided by 255; the target mask is 0/1; pixels without a depth return stay black with no
/// return (the renderer's background); robot pixels become ignored pixels (no return, no loss)
/// when settings.ignore_robot.
Expected<frames::TrainingFrame> to_training_frame(const msg::RgbdFrame& frame, const FrameConversionSettings& settings = {});

}  // namespace agdds::msg_convert
