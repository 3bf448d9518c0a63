#pragma once
// Geometric pre-check of a grasp candidate before its physics trial: is the open hand (fingers at
// the candidate's opening) free of the scene at the pregrasp and at the grasp pose? A hand that
// starts inside an object or the table cannot execute the grasp, and the floating trial would not
// notice (it leaves objects away from the target out of the physics). Such a candidate is a
// failure without physics (grasp dataset labels).

#include <optional>
#include <string>
#include <vector>

#include "agdds/arm_sim/grasp_trial.hpp"
#include "agdds/arm_sim/scene.hpp"
#include "agdds/robot/collision_check.hpp"
#include "agdds/robot/robot_description.hpp"

namespace agdds::arm_sim {

/// hand_T_link of every link of the hand subtree (indexed like robot.links; identity for links
/// outside the subtree) with each prismatic finger joint at min(finger_q_m, its upper limit).
std::vector<Pose> hand_link_poses(const robot::RobotDescription& robot, int hand_link, double finger_q_m);

class HandClearanceCheck {
 public:
  /// Samples the scene's objects (render meshes, every `sample_spacing_m`) once. `tolerance_m`:
  /// how deep a sample may sit inside a hand shape before it counts (grazing contact is allowed).
  /// Throws std::out_of_range when the robot lacks options.hand_link / tcp_link.
  HandClearanceCheck(const Scene& scene, const robot::RobotDescription& robot, const GraspTrialOptions& options = {},
                     double sample_spacing_m = 0.003, double tolerance_m = 0.001);

  /// "" when the open hand is clear of every object and the table at both poses; else why, e.g.
  /// "at the grasp pose panda_leftfinger is 4.2 mm inside object 3". Throws std::invalid_argument
  /// for a non-finite pose or an opening that is not positive.
  std::string check(const GraspCandidate& grasp) const;

 private:
  const robot::RobotDescription& robot_;
  GraspTrialOptions options_;
  double tolerance_m_;
  double table_z_m_;
  int hand_ = -1;
  Pose tcp_T_hand_ = Pose::Identity();
  std::vector<robot::Obstacle> objects_;
};

/// A grasp labelled the way the grasp dataset labels it: a hand the pre-check finds blocked fails
/// without physics; otherwise the floating trial decides.
struct GraspLabel {
  GraspOutcome outcome = GraspOutcome::kFail;
  std::string blocked;                    ///< the pre-check's reason; "" when the trial ran
  std::optional<GraspTrialResult> trial;  ///< the floating trial, when it ran
};

/// The label of `grasp`, with `blocked` = HandClearanceCheck::check(grasp) already computed by the
/// caller (the dataset counts blocked candidates before it labels them).
GraspLabel label_checked_grasp(const Scene& scene, const robot::RobotDescription& robot, const GraspTrialOptions& trial,
                               const GraspCandidate& grasp, std::string blocked);

/// The label of `grasp`: `precheck` first, then the floating trial with `trial`.
inline GraspLabel label_grasp(const Scene& scene, const robot::RobotDescription& robot, const HandClearanceCheck& precheck,
                              const GraspTrialOptions& trial, const GraspCandidate& grasp) {
  return label_checked_grasp(scene, robot, trial, grasp, precheck.check(grasp));
}

}  // namespace agdds::arm_sim
