#include "agdds/robot/joint_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "agdds/robot/robot_model.hpp"

namespace agdds::robot {
namespace {

// Largest joint change between consecutive waypoints (the path's length measure).
std::vector<double> segment_lengths(const std::vector<Eigen::VectorXd>& w) {
  std::vector<double> len;
  for (size_t i = 1; i < w.size(); ++i) len.push_back((w[i] - w[i - 1]).cwiseAbs().maxCoeff());
  return len;
}

// Peak ds/dt and d2s/dt2 of the quintic time scaling over a unit duration.
constexpr double kQuinticPeakVelocity = 1.875;
constexpr double kQuinticPeakAcceleration = 5.773502691896258;  // 10 / sqrt(3)

}  // namespace

JointTrajectory::JointTrajectory(std::vector<Eigen::VectorXd> waypoints, double duration_s, Timing timing)
    : waypoints_(std::move(waypoints)), duration_s_(duration_s), timing_(timing) {
  if (waypoints_.empty()) throw std::invalid_argument("JointTrajectory: no waypoints");
  if (!(duration_s_ > 0) || !std::isfinite(duration_s_))
    throw std::invalid_argument("JointTrajectory: duration must be positive and finite");
  for (const auto& w : waypoints_) {
    if (w.size() != waypoints_[0].size()) throw std::invalid_argument("JointTrajectory: waypoints differ in size");
    if (!w.allFinite()) throw std::invalid_argument("JointTrajectory: waypoint is not finite");
  }
  const std::vector<double> len = segment_lengths(waypoints_);
  double total = 0;
  for (double l : len) total += l;
  s_knots_.assign(waypoints_.size(), 0.0);
  for (size_t i = 1; i < waypoints_.size(); ++i)
    s_knots_[i] = total > 0 ? s_knots_[i - 1] + len[i - 1] / total : static_cast<double>(i) / (waypoints_.size() - 1);
  s_knots_.back() = 1.0;
}

double JointTrajectory::quintic_duration(const std::vector<Eigen::VectorXd>& waypoints, const Eigen::VectorXd& max_velocity,
                                         double max_acceleration, double min_duration_s) {
  if (waypoints.size() < 2) return min_duration_s;
  const std::vector<double> len = segment_lengths(waypoints);
  double total = 0;
  for (double l : len) total += l;
  if (total <= 0) return min_duration_s;
  double T = min_duration_s;
  for (size_t i = 1; i < waypoints.size(); ++i) {
    if (len[i - 1] <= 0) continue;
    // dq/ds on this segment (s runs 0..1 over the total length).
    const Eigen::VectorXd dq_ds = (waypoints[i] - waypoints[i - 1]) * (total / len[i - 1]);
    for (int j = 0; j < dq_ds.size(); ++j) {
      const double v = std::abs(dq_ds[j]);
      if (j < max_velocity.size() && max_velocity[j] > 0 && std::isfinite(max_velocity[j]))
        T = std::max(T, kQuinticPeakVelocity * v / max_velocity[j]);
      if (max_acceleration > 0) T = std::max(T, std::sqrt(kQuinticPeakAcceleration * v / max_acceleration));
    }
  }
  return T;
}

JointTrajectory::Sample JointTrajectory::at(double t) const {
  if (waypoints_.empty()) throw std::logic_error("JointTrajectory::at on an empty trajectory");
  const Eigen::Index n = waypoints_[0].size();
  Sample out{waypoints_.back(), Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  if (waypoints_.size() == 1) {
    out.q = waypoints_[0];
    return out;
  }
  const double tau = std::clamp(t / duration_s_, 0.0, 1.0);
  double s = tau, ds = 1.0 / duration_s_, dds = 0.0;
  if (timing_ == Timing::kQuintic) {
    const double t2 = tau * tau, t3 = t2 * tau;
    s = t3 * (10 - 15 * tau + 6 * t2);
    ds = 30 * t2 * (1 - 2 * tau + t2) / duration_s_;
    dds = 60 * tau * (1 - 3 * tau + 2 * t2) / (duration_s_ * duration_s_);
  }
  const bool moving = t > 0 && t < duration_s_;
  const size_t k = std::min<size_t>(
      std::upper_bound(s_knots_.begin(), s_knots_.end(), s) - s_knots_.begin(), s_knots_.size() - 1);
  const size_t i = k == 0 ? 0 : k - 1;
  const double span = s_knots_[i + 1] - s_knots_[i];
  const Eigen::VectorXd dq_ds = span > 0 ? Eigen::VectorXd((waypoints_[i + 1] - waypoints_[i]) / span)
                                         : Eigen::VectorXd::Zero(n);
  out.q = waypoints_[i] + dq_ds * (s - s_knots_[i]);
  if (moving) {
    out.qd = dq_ds * ds;
    out.qdd = dq_ds * dds;  // the path's corners are not smoothed: waypoints are meant to be dense
  }
  return out;
}

Eigen::VectorXd JointTrajectory::peak_velocity() const {
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(waypoints_.empty() ? 0 : waypoints_[0].size());
  for (int k = 1; k < 1000; ++k) peak = peak.cwiseMax(at(duration_s_ * k / 1000.0).qd.cwiseAbs());
  return peak;
}

Eigen::VectorXd velocity_limits(const RobotModel& model) {
  Eigen::VectorXd v(model.dof());
  for (int i = 0; i < model.dof(); ++i) v[i] = model.description().joints[model.q_joints()[i]].velocity;
  return v;
}

}  // namespace agdds::robot
