#pragma once
// Checks on incoming messages. Each returns an empty string when the message is usable, otherwise
// a reason a person can act on ("depth_m has 100 values, expected 76800 (320x240)").

#include <string>

#include "agdds/msg/camera.h"
#include "agdds/msg/common.h"

namespace agdds::msg_convert {

/// Finite position and a finite unit quaternion (|q| within 1e-3 of 1).
std::string validate_pose(const msg::Pose& pose);

/// Positive size, finite positive focal lengths, 0 < near < far, size within the frame bounds.
std::string validate_intrinsics(const msg::CameraIntrinsics& k);

/// Intrinsics and pose valid, every image buffer sized to width x height, depth finite and >= 0,
/// target mask values 0/1, and at least one valid depth pixel.
std::string validate_rgbd_frame(const msg::RgbdFrame& frame);

}  // namespace agdds::msg_convert
