#pragma once
// A joint-space trajectory: the piecewise-linear path through waypoints, parameterised by the
// largest joint change (so equal steps in s move the busiest joint equally), timed either rest to
// rest with a quintic time scaling or at constant speed. Pure function of time: a controller can
// evaluate it inside the integrator at any t.

#include <Eigen/Core>
#include <vector>

namespace agdds::robot {

class RobotModel;

class JointTrajectory {
 public:
  enum class Timing {
    kQuintic,  ///< s(t) = 10 tau^3 - 15 tau^4 + 6 tau^5: starts and ends at rest
    kLinear,   ///< s(t) = tau: constant speed along the path (a moving set point)
  };
  struct Sample {
    Eigen::VectorXd q, qd, qdd;
  };

  JointTrajectory() = default;
  /// Preconditions: >= 1 waypoint, all of one size and finite, duration_s > 0. Throws
  /// std::invalid_argument otherwise. One waypoint (or all equal) holds that configuration.
  JointTrajectory(std::vector<Eigen::VectorXd> waypoints, double duration_s, Timing timing = Timing::kQuintic);

  /// The shortest rest-to-rest quintic duration through `waypoints` with every joint within
  /// max_velocity (per q entry; <= 0 or non-finite entries are ignored) and max_acceleration
  /// (the same for every joint), and at least min_duration_s.
  static double quintic_duration(const std::vector<Eigen::VectorXd>& waypoints, const Eigen::VectorXd& max_velocity,
                                 double max_acceleration, double min_duration_s);

  double duration() const { return duration_s_; }
  const std::vector<Eigen::VectorXd>& waypoints() const { return waypoints_; }
  bool empty() const { return waypoints_.empty(); }
  /// State at time t (clamped into [0, duration]: before the start and after the end it holds
  /// still there, with zero velocity and acceleration).
  Sample at(double t) const;
  /// Largest |qd| of each joint over the trajectory (sampled finely), for tests and reports.
  Eigen::VectorXd peak_velocity() const;

 private:
  std::vector<Eigen::VectorXd> waypoints_;
  std::vector<double> s_knots_;  ///< path parameter at each waypoint, 0 .. 1
  double duration_s_ = 0;
  Timing timing_ = Timing::kQuintic;
};

/// Per-q velocity limits of a robot (URDF <limit velocity>), in q order; 0 where none is given.
Eigen::VectorXd velocity_limits(const RobotModel& model);

}  // namespace agdds::robot
