#pragma once
// Damped-least-squares inverse kinematics for the pose of one link, within joint limits, from
// several seeds. Deterministic for a given options.rng_seed.

#include <Eigen/Core>
#include <string>

#include "agdds/robot/robot_model.hpp"

namespace agdds::robot {

struct IkOptions {
  Eigen::VectorXd initial_q;  ///< first seed (e.g. the current configuration); empty = neutral_q()
  int random_seeds = 16;      ///< further seeds drawn uniformly within the limits
  unsigned rng_seed = 1;
  int max_iterations = 150;   ///< per seed
  double damping = 0.05;      ///< DLS lambda (m-equivalent)
  double max_step_rad = 0.3;  ///< per-iteration cap on the largest joint change
  double position_tolerance_m = 1e-4;
  double rotation_tolerance_rad = 1e-3;
  /// Weight of the rotation error (1 m of position ~ 1/weight rad); 0 solves position only.
  double rotation_weight = 0.3;
};

struct IkResult {
  bool reachable = false;
  Eigen::VectorXd q;             ///< best configuration found (within limits), also when unreachable
  double position_error_m = 0;   ///< of q
  double rotation_error_rad = 0;
  int seeds_tried = 0;
  std::string reason;            ///< why unreachable; empty when reachable
};

/// Finds q with root_T_link(q) = target within tolerance. Only joints of the chain from the root
/// to `link` move; the others keep their initial_q values. Throws std::invalid_argument when the
/// target is not a finite rigid transform or initial_q has the wrong size.
IkResult solve_ik(const RobotModel& model, int link, const Pose& root_T_target, const IkOptions& options = {});
IkResult solve_ik(const RobotModel& model, const std::string& link, const Pose& root_T_target,
                  const IkOptions& options = {});

}  // namespace agdds::robot
