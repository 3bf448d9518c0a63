#pragma once
// Rigid transforms. Convention: a_T_b maps points expressed in frame b into frame a
// (p_a = a_T_b * p_b). Rotations are Eigen quaternions, translations in metres.

#include <Eigen/Geometry>

namespace agdds::geometry {

using Pose = Eigen::Isometry3d;

/// Exponential map of so(3): rotation vector (axis * angle, rad) -> rotation matrix.
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& omega);

/// Logarithm of SO(3): rotation matrix -> rotation vector with angle in [0, pi].
Eigen::Vector3d so3_log(const Eigen::Matrix3d& R);

/// Skew-symmetric matrix of w: so3_hat(w) * x = w.cross(x).
Eigen::Matrix3d so3_hat(const Eigen::Vector3d& w);

/// Left Jacobian of SO(3): so3_exp(omega + d) ~= so3_exp(so3_left_jacobian(omega) * d) * so3_exp(omega)
/// to first order in d. Also couples translation and rotation in se3_exp (t = J_l(omega) v).
Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& omega);

/// Right Jacobian of SO(3): so3_exp(omega + d) ~= so3_exp(omega) * so3_exp(so3_right_jacobian(omega) * d).
/// Equals so3_left_jacobian(-omega).
Eigen::Matrix3d so3_right_jacobian(const Eigen::Vector3d& omega);

/// Inverses of the two Jacobians (closed form). Precondition: |omega| < 2 pi (they are singular there);
/// no check, callers pass logarithms (|omega| <= pi).
Eigen::Matrix3d so3_left_jacobian_inverse(const Eigen::Vector3d& omega);
Eigen::Matrix3d so3_right_jacobian_inverse(const Eigen::Vector3d& omega);

/// Exponential map of se(3) with xi = (v, omega): translation part first, rotation part last.
Pose se3_exp(const Eigen::Matrix<double, 6, 1>& xi);

/// Logarithm of SE(3), the inverse of se3_exp.
Eigen::Matrix<double, 6, 1> se3_log(const Pose& T);

/// Builds a pose from a translation and a quaternion (normalised here).
Pose make_pose(const Eigen::Vector3d& t, const Eigen::Quaterniond& q);

/// Camera pose world_T_camera for an optical frame (x right, y down, z forward) placed at `eye`
/// looking at `target`. `up_hint` is the world direction that should appear upwards in the image;
/// when it is (nearly) parallel to the viewing direction a perpendicular fallback is used.
Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
             const Eigen::Vector3d& up_hint = Eigen::Vector3d::UnitZ());

/// Angle (rad) of the relative rotation between two poses.
double rotation_distance_rad(const Pose& a, const Pose& b);

/// True when all entries are finite and the quaternion norm is within `tol` of 1.
bool is_valid_unit_quaternion(double w, double x, double y, double z, double tol = 1e-3);

}  // namespace agdds::geometry
