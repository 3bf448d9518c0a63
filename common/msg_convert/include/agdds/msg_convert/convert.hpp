#pragma once
// IDL message <-> maths type conversions. Only for messages that passed validate_* (validate.hpp).

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/geometry/se3.hpp"
#include "agdds/msg/common.h"

namespace agdds::msg_convert {

geometry::Pose to_pose(const msg::Pose& m);  ///< normalises the quaternion
msg::Pose to_msg(const geometry::Pose& p);

Eigen::Vector3d to_eigen(const msg::Vector3& v);
msg::Vector3 to_msg(const Eigen::Vector3d& v);

camera::PinholeCamera to_camera(const msg::CameraIntrinsics& m);
msg::CameraIntrinsics to_msg(const camera::PinholeCamera& c);

}  // namespace agdds::msg_convert
