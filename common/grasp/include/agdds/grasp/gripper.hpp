#pragma once
// The gripper of arm_sim (services/arm_sim/models/panda_like.urdf) in its tcp frame (panda_tcp):
// approach axis z (from the palm towards the fingertips), closing axis x (the fingers move along
// +-x), origin between the fingertips' inner faces on the approach axis, 10.34 cm ahead of the
// hand frame. One definition for arm_sim, inference and view selection; the test checks these
// numbers against the URDF.

#include <Eigen/Core>

#include "agdds/grasp/grasp_coordinates.hpp"

namespace agdds::grasp {

/// Hand and finger boxes of panda_like.urdf, expressed in the tcp frame (metres).
struct PandaLikeGripper {
  static constexpr double kFingerStrokeM = 0.04;       ///< each finger: 0 closed .. 0.04 open (width = sum)
  static constexpr double kHandToTcpM = 0.1034;        ///< tcp origin on the hand's z axis
  static constexpr double kFingerThicknessM = 0.012;   ///< finger box along x (outwards of its inner face)
  static constexpr double kFingerWidthM = 0.02;        ///< finger box along y
  static constexpr double kFingerLengthM = 0.054;      ///< finger box along z
  static constexpr double kFingerBaseZM = 0.0584 - kHandToTcpM;  ///< finger joints (box bottom), -0.045
  static constexpr double kPalmSizeXM = 0.2, kPalmSizeYM = 0.06, kPalmSizeZM = 0.052;
  static constexpr double kPalmCentreZM = 0.0324 - kHandToTcpM;  ///< -0.071
};

/// Approach axis (tcp z) of a grasp, in the grasp's parent frame.
inline Eigen::Vector3d approach_axis(const Pose& parent_T_tcp) { return parent_T_tcp.linear().col(2); }
/// Closing axis (tcp x) of a grasp, in the grasp's parent frame.
inline Eigen::Vector3d closing_axis(const Pose& parent_T_tcp) { return parent_T_tcp.linear().col(0); }

/// The tcp frame at `position` with z = approach and x = the part of closing_hint orthogonal to it.
/// Preconditions: approach non-zero and closing_hint not parallel to it (std::invalid_argument).
Pose make_tcp_frame(const Eigen::Vector3d& position, const Eigen::Vector3d& approach, const Eigen::Vector3d& closing_hint);

/// The 30 fixed query points of the grasp model in the tcp frame (fingers at full opening):
/// 8 on the palm (5 along the front face, 3 behind it), 10 per finger (8 on the inner face over its
/// length and width, 2 on the outer face), 2 on the approach axis between the fingers (tcp and 2 cm
/// behind it). Columns in that order; the same matrix on every call.
const Eigen::Matrix3Xd& gripper_query_points_tcp();

}  // namespace agdds::grasp
