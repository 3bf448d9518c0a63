#include "agdds/arm_sim/arm_motion.hpp"

#include <ctime>
#include <string>
#include <stdexcept>

#include "agdds/robot/camera_reach.hpp"
#include "arm_control.hpp"
#include "cpu_time.hpp"

namespace agdds::arm_sim {

Eigen::VectorXd ready_configuration(const robot::RobotModel& model) { return robot::panda_ready_q(model); }

robot::JointTrajectory timed_joint_path(const robot::RobotModel& model, std::vector<Eigen::VectorXd> waypoints,
                                        double velocity_fraction, double max_acceleration) {
  const double T = robot::JointTrajectory::quintic_duration(waypoints, velocity_fraction * robot::velocity_limits(model),
                                                            max_acceleration, 0.2);
  return robot::JointTrajectory(std::move(waypoints), T);
}

ArmMotionResult simulate_arm_motion(const robot::RobotModel& model, const robot::JointTrajectory& trajectory,
                                    const ArmMotionOptions& o) {
  if (trajectory.empty() || trajectory.waypoints()[0].size() != model.dof())
    throw std::invalid_argument("simulate_arm_motion: trajectory size differs from the robot's " +
                                std::to_string(model.dof()) + " joints");
  const double cpu0 = cpu_seconds();
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  SimTK::GeneralForceSubsystem forces(system);
  const SimTK::Force::Gravity gravity(forces, matter, -SimTK::ZAxis, 9.81);
  robot::SimbodyRobotOptions ro;  // welded at the origin, limits and damping, no contact
  const robot::SimbodyRobot built = robot::add_robot_to_system(model.description(), matter, forces, ro);
  ArmControlGains gains;
  gains.omega_rad_s = o.omega_rad_s;
  gains.finger_force_n = o.finger_force_n;
  auto* tracker = new ArmTracker(matter, gravity, model, built, o.finger_joints, gains);
  SimTK::Force::Custom(forces, tracker);  // the force subsystem owns the tracker

  SimTK::State state = system.realizeTopology();
  system.realizeModel(state);
  const Eigen::VectorXd q0 = trajectory.waypoints()[0];
  set_arm_q(matter, model, built, q0, state);
  // Fingers hold their starting opening (both fingers are driven to one goal: the first one's).
  for (int k = 0; k < model.dof(); ++k)
    for (const auto& f : o.finger_joints)
      if (model.description().joints[model.q_joints()[k]].name == f) {
        tracker->finger_q_goal = q0[k];
        break;
      }
  tracker->follow(&trajectory, 0.0);

  SimTK::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(o.accuracy);
  integ.setAllowInterpolation(false);
  integ.setMaximumStepSize(0.01);
  SimTK::TimeStepper ts(system, integ);
  ts.initialize(state);
  ArmMotionResult r;
  const double t_end = trajectory.duration() + o.settle_s;
  for (double t = 0.01; t < t_end + 5e-3; t += 0.01) {
    ts.stepTo(std::min(t, t_end));
    r.max_tracking_error_rad = std::max(r.max_tracking_error_rad, tracker->tracking_error(integ.getState()));
  }
  const SimTK::State& s = integ.getState();
  r.q_final = tracker->q(s);
  r.final_tracking_error_rad = tracker->tracking_error(s);
  r.simulated_s = s.getTime();
  r.cpu_s = cpu_seconds() - cpu0;
  return r;
}

}  // namespace agdds::arm_sim
