#include "arm_control.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace agdds::arm_sim {

ArmTracker::ArmTracker(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::Force::Gravity& gravity,
                       const robot::RobotModel& model, const robot::SimbodyRobot& built,
                       const std::vector<std::string>& finger_joints, const ArmControlGains& gains)
    : matter_(matter), gravity_(gravity), gains_(gains) {
  const auto& joints = model.description().joints;
  for (int ji : model.q_joints()) {
    if (!built.joint_body[ji].isValid())
      throw std::invalid_argument("ArmTracker: joint " + joints[ji].name + " is not in the Simbody system");
    body_.push_back(built.joint_body[ji]);
    finger_.push_back(std::find(finger_joints.begin(), finger_joints.end(), joints[ji].name) != finger_joints.end());
    effort_.push_back(joints[ji].effort > 0 ? joints[ji].effort : std::numeric_limits<double>::infinity());
    damping_.push_back(joints[ji].damping);
  }
}

Eigen::VectorXd ArmTracker::q(const SimTK::State& s) const {
  Eigen::VectorXd q(static_cast<Eigen::Index>(body_.size()));
  for (size_t k = 0; k < body_.size(); ++k) q[k] = matter_.getMobilizedBody(body_[k]).getOneQ(s, 0);
  return q;
}

double ArmTracker::tracking_error(const SimTK::State& s) const {
  if (!trajectory_) return 0;
  const Eigen::VectorXd qd = trajectory_->at(s.getTime() - t0_).q, qs = q(s);
  double e = 0;
  for (size_t k = 0; k < body_.size(); ++k)
    if (!finger_[k]) e = std::max(e, std::abs(qd[k] - qs[k]));
  return e;
}

void ArmTracker::calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                           SimTK::Vector& mobility_forces) const {
  const double kp = gains_.omega_rad_s * gains_.omega_rad_s, kd = 2.0 * gains_.omega_rad_s;
  if (trajectory_) {
    const robot::JointTrajectory::Sample d = trajectory_->at(s.getTime() - t0_);
    // Desired accelerations of the arm joints; fingers and everything else (objects) at zero.
    SimTK::Vector udot(s.getNU(), 0.0);
    for (size_t k = 0; k < body_.size(); ++k) {
      if (finger_[k]) continue;
      const SimTK::MobilizedBody& mb = matter_.getMobilizedBody(body_[k]);
      udot[mb.getFirstUIndex(s)] = d.qdd[k] + kp * (d.q[k] - mb.getOneQ(s, 0)) + kd * (d.qd[k] - mb.getOneU(s, 0));
    }
    // Inverse dynamics with gravity as the only applied force: M udot + C - G.
    SimTK::Vector tau;
    matter_.calcResidualForceIgnoringConstraints(s, SimTK::Vector(s.getNU(), 0.0), gravity_.getBodyForces(s), udot, tau);
    for (size_t k = 0; k < body_.size(); ++k) {
      if (finger_[k]) continue;
      const SimTK::MobilizedBody& mb = matter_.getMobilizedBody(body_[k]);
      const double K = gains_.min_stiffness_nm_per_rad, D = 2.0 * std::sqrt(K * 0.02);
      const double t = tau[mb.getFirstUIndex(s)] + damping_[k] * mb.getOneU(s, 0) + K * (d.q[k] - mb.getOneQ(s, 0)) +
                       D * (d.qd[k] - mb.getOneU(s, 0));
      mb.applyOneMobilityForce(s, SimTK::MobilizerUIndex(0), std::clamp(t, -effort_[k], effort_[k]), mobility_forces);
    }
  }
  for (size_t k = 0; k < body_.size(); ++k) {
    if (!finger_[k]) continue;
    const SimTK::MobilizedBody& f = matter_.getMobilizedBody(body_[k]);
    f.applyOneMobilityForce(s, SimTK::MobilizerUIndex(0),
                            finger_force(finger_q_goal, f.getOneQ(s, 0), f.getOneU(s, 0), gains_.finger_force_n), mobility_forces);
  }
}

void set_arm_q(const SimTK::SimbodyMatterSubsystem& matter, const robot::RobotModel& model, const robot::SimbodyRobot& built,
               const Eigen::VectorXd& q, SimTK::State& state) {
  for (int k = 0; k < model.dof(); ++k) {
    const SimTK::MobilizedBody& mb = matter.getMobilizedBody(built.joint_body[model.q_joints()[k]]);
    mb.setOneQ(state, 0, q[k]);
    mb.setOneU(state, 0, 0.0);
  }
}

}  // namespace agdds::arm_sim
