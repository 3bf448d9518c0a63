#pragma once
// Internal: joint control of the whole arm in a Simbody system (compile with
// AGDDS_SIMBODY_COMPILE_OPTIONS). Shared by arm motions (camera moves) and full-arm grasp trials.

#include <algorithm>
#include <string>
#include <vector>

#include "agdds/robot/joint_trajectory.hpp"
#include "agdds/robot/robot_model.hpp"
#include "agdds/robot/simbody_robot.hpp"

namespace agdds::arm_sim {

struct ArmControlGains {
  /// Closed-loop natural frequency of each arm joint (critically damped computed-torque control):
  /// 30 rad/s makes the hand about as stiff as the floating hand's 3000 N/m.
  double omega_rad_s = 30.0;
  double finger_force_n = 20.0;  ///< closing force limit per finger
  /// Every arm joint at least this stiff (N m/rad) against disturbances, with damping
  /// 2 sqrt(K * 0.02 kg m^2) on top of the computed-torque feedback: on its own that feedback is
  /// M_jj * omega^2, only 10-40 N m/rad at the light wrist joints, and contact in clutter turned
  /// the hand by up to 0.2 rad where the floating hand keeps its orientation exactly. With 1000
  /// (a stiff position-controlled arm) the largest tracking error on pile seed 5's grasps fell from
  /// 0.18 to 0.05 rad and 4 of its 5 executed grasps matched the floating trial (3 without); on
  /// seed 1, 8 of 8 (7 of 8 with 300).
  double min_stiffness_nm_per_rad = 1000.0;
};

/// Force-limited position control of one finger (goal and q in m, u in m/s): the grasp's squeeze.
inline double finger_force(double goal_m, double q_m, double u_mps, double limit_n) {
  return std::clamp(2000.0 * (goal_m - q_m) - 20.0 * u_mps, -limit_n, limit_n);
}

/// Computed-torque tracking of a JointTrajectory for every moving joint that is not a finger
/// (tau = M(q) (qdd_d + Kp e + Kd de) + C(q, u) - G(q) + damping u, clamped to the URDF effort),
/// and force-limited position control of the fingers. The trajectory and finger goal are set
/// outside the State: change them only between integrator ticks, with interpolation off
/// (docs/arm_sim.md, Simbody 3.7 facts). Contact forces are disturbances the feedback resists.
class ArmTracker : public SimTK::Force::Custom::Implementation {
 public:
  ArmTracker(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::Force::Gravity& gravity,
             const robot::RobotModel& model, const robot::SimbodyRobot& built, const std::vector<std::string>& finger_joints,
             const ArmControlGains& gains);

  /// Tracks `trajectory` (q order of the RobotModel; finger entries ignored) with its time 0 at
  /// simulation time t0. The trajectory must outlive its use.
  void follow(const robot::JointTrajectory* trajectory, double t0) {
    trajectory_ = trajectory;
    t0_ = t0;
  }
  double finger_q_goal = 0.04;  ///< opening of each finger, m

  /// Current q (RobotModel order) and the largest |q_desired - q| over the arm joints now.
  Eigen::VectorXd q(const SimTK::State& s) const;
  double tracking_error(const SimTK::State& s) const;

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& body_forces,
                 SimTK::Vector_<SimTK::Vec3>& particle_forces, SimTK::Vector& mobility_forces) const override;
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  const SimTK::Force::Gravity& gravity_;
  std::vector<SimTK::MobilizedBodyIndex> body_;  ///< per q entry
  std::vector<bool> finger_;
  std::vector<double> effort_, damping_;
  ArmControlGains gains_;
  const robot::JointTrajectory* trajectory_ = nullptr;
  double t0_ = 0;
};

/// Sets the arm's joint positions (RobotModel order) and zero velocities in `state` (Model stage).
void set_arm_q(const SimTK::SimbodyMatterSubsystem& matter, const robot::RobotModel& model,
               const robot::SimbodyRobot& built, const Eigen::VectorXd& q, SimTK::State& state);

}  // namespace agdds::arm_sim
