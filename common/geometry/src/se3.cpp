#include "agdds/geometry/se3.hpp"

#include <cmath>

namespace agdds::geometry {
namespace {
Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d W;
  W << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return W;
}
}  // namespace

Eigen::Matrix3d so3_hat(const Eigen::Vector3d& w) { return hat(w); }

Eigen::Matrix3d so3_exp(const Eigen::Vector3d& omega) {
  const double theta = omega.norm();
  if (theta < 1e-12) return Eigen::Matrix3d::Identity() + hat(omega);
  return Eigen::AngleAxisd(theta, omega / theta).toRotationMatrix();
}

Eigen::Vector3d so3_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

Eigen::Matrix3d so3_left_jacobian(const Eigen::Vector3d& omega) {
  const double theta = omega.norm();
  const Eigen::Matrix3d W = hat(omega);
  if (theta < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * W + W * W / 6.0;
  const double t2 = theta * theta;
  return Eigen::Matrix3d::Identity() + (1.0 - std::cos(theta)) / t2 * W +
         (theta - std::sin(theta)) / (t2 * theta) * W * W;
}

Eigen::Matrix3d so3_right_jacobian(const Eigen::Vector3d& omega) { return so3_left_jacobian(-omega); }

Eigen::Matrix3d so3_left_jacobian_inverse(const Eigen::Vector3d& omega) {
  const double theta = omega.norm();
  const Eigen::Matrix3d W = hat(omega);
  // Series 1/t^2 - (1 + cos t) / (2 t sin t) = 1/12 + t^2/720 + ... below 1e-4.
  const double b = theta < 1e-4 ? 1.0 / 12.0 + theta * theta / 720.0
                                : 1.0 / (theta * theta) - (1.0 + std::cos(theta)) / (2.0 * theta * std::sin(theta));
  return Eigen::Matrix3d::Identity() - 0.5 * W + b * W * W;
}

Eigen::Matrix3d so3_right_jacobian_inverse(const Eigen::Vector3d& omega) { return so3_left_jacobian_inverse(-omega); }

Pose se3_exp(const Eigen::Matrix<double, 6, 1>& xi) {
  const Eigen::Vector3d v = xi.head<3>();
  const Eigen::Vector3d w = xi.tail<3>();
  Pose T = Pose::Identity();
  T.linear() = so3_exp(w);
  T.translation() = so3_left_jacobian(w) * v;
  return T;
}

Eigen::Matrix<double, 6, 1> se3_log(const Pose& T) {
  const Eigen::Vector3d w = so3_log(T.linear());
  Eigen::Matrix<double, 6, 1> xi;
  xi.head<3>() = so3_left_jacobian(w).inverse() * T.translation();
  xi.tail<3>() = w;
  return xi;
}

Pose make_pose(const Eigen::Vector3d& t, const Eigen::Quaterniond& q) {
  Pose T = Pose::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = t;
  return T;
}

Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up_hint) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d up = up_hint.normalized();
  if (std::abs(z.dot(up)) > 0.999) up = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  // Image y points down, so the camera's y axis is the negative of the projected up vector.
  const Eigen::Vector3d x = z.cross(up).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Pose T = Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

double rotation_distance_rad(const Pose& a, const Pose& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
}

bool is_valid_unit_quaternion(double w, double x, double y, double z, double tol) {
  if (!std::isfinite(w) || !std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z)) return false;
  return std::abs(std::sqrt(w * w + x * x + y * y + z * z) - 1.0) <= tol;
}

}  // namespace agdds::geometry
