#pragma once
// Floating-gripper grasp trial: the robot's hand alone (no arm) executes one grasp in the scene's
// physics: start 5 cm back along the approach axis with the fingers open, approach, close with a
// force limit, lift, hold. Ground truth for grasp labels; outcome classes as in method.md section 6.

#include <string>

#include "agdds/arm_sim/scene.hpp"
#include "agdds/robot/robot_description.hpp"

namespace agdds::arm_sim {

/// A grasp: the pose of the tool-centre-point frame (approach axis z, closing axis x).
struct GraspCandidate {
  Pose world_T_tcp = Pose::Identity();
};

struct GraspTrialOptions {
  std::string hand_link = "panda_hand";
  std::string tcp_link = "panda_tcp";
  std::string finger_joints[2] = {"panda_finger_joint1", "panda_finger_joint2"};
  double pregrasp_m = 0.05;
  double lift_m = 0.10;
  double finger_force_n = 20.0;  ///< closing force limit per finger
  double finger_friction = 1.0;
};

enum class GraspOutcome { kSuccess, kDrop, kFail };
const char* outcome_name(GraspOutcome outcome);

struct GraspTrialResult {
  GraspOutcome outcome = GraspOutcome::kFail;
  double final_width_m = 0.0;     ///< finger opening at the end
  double closed_width_m = 0.0;    ///< finger opening after closing, before the lift
  double target_lift_m = 0.0;     ///< target centre height gain at the end
  double target_max_displacement_m = 0.0;
  int lifted_other_id = -1;       ///< a non-target object that ended lifted, or -1
  double simulated_s = 0.0;
  double cpu_s = 0.0;
  std::string detail;
};

/// Runs one trial. Preconditions: the scene has a target; the description has the hand, tcp and
/// finger joints named in options. Throws std::invalid_argument otherwise or for a non-rigid pose.
GraspTrialResult run_floating_grasp_trial(const Scene& scene, const robot::RobotDescription& robot,
                                          const GraspCandidate& grasp, const GraspTrialOptions& options = {});

}  // namespace agdds::arm_sim
