#pragma once
// Joint trajectories executed by the simulated arm: the whole URDF arm in Simbody (welded at the
// world origin, no contact: paths are collision-checked before they run), driven by computed-torque
// joint control (gravity, inertia and damping compensated, efforts clamped to the URDF limits).

#include <string>
#include <vector>

#include "agdds/robot/joint_trajectory.hpp"
#include "agdds/robot/robot_model.hpp"

namespace agdds::arm_sim {

struct ArmMotionOptions {
  double omega_rad_s = 30.0;   ///< closed-loop natural frequency of each joint
  double settle_s = 0.1;       ///< held at the end of the trajectory before the final state is read
  double accuracy = 1e-5;      ///< integrator relative accuracy
  /// Joints held by force-limited position control at their start value instead of tracking.
  std::vector<std::string> finger_joints = {"panda_finger_joint1", "panda_finger_joint2"};
  double finger_force_n = 20.0;
};

struct ArmMotionResult {
  Eigen::VectorXd q_final;          ///< simulated configuration at the end (RobotModel q order)
  double max_tracking_error_rad = 0;  ///< largest |q_desired - q| of an arm joint during the motion
  double final_tracking_error_rad = 0;
  double simulated_s = 0;
  double cpu_s = 0;
};

/// Simulates `trajectory` (which starts where the arm is: its first waypoint is the initial state,
/// at rest) and returns where the arm ends. Throws std::invalid_argument on a trajectory whose
/// size differs from the model's dof.
ArmMotionResult simulate_arm_motion(const robot::RobotModel& model, const robot::JointTrajectory& trajectory,
                                    const ArmMotionOptions& options = {});

/// The arm's "ready" configuration (Panda-like: elbow up, hand pointing down over the table);
/// joints the arm does not have by the panda_joint1..7 names keep the neutral configuration.
Eigen::VectorXd ready_configuration(const robot::RobotModel& model);

/// A rest-to-rest trajectory through `waypoints` at a fraction of the URDF velocity limits and at
/// most `max_acceleration` rad/s^2 (at least 0.2 s).
robot::JointTrajectory timed_joint_path(const robot::RobotModel& model, std::vector<Eigen::VectorXd> waypoints,
                                        double velocity_fraction = 0.5, double max_acceleration = 3.0);

}  // namespace agdds::arm_sim
