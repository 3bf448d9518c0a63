#pragma once
// Grasp trials in the scene's contact physics: start 5 cm back along the approach axis with the
// fingers open (to the candidate's opening), approach, close with a force limit, lift, hold;
// outcome classes as in method.md section 6. Two ways to move the hand, on one schedule and one
// outcome rule:
//  - floating gripper: the robot's hand alone (no arm) on a position-controlled translation
//    mobilizer. Fast: the ground truth for grasp labels.
//  - full arm: the whole URDF arm welded at the origin, joint-controlled along IK paths
//    (plan_arm_grasp); what arm_sim executes. Only the hand subtree has contact surfaces: the
//    arm's own links are collision-checked geometrically before a plan runs.

#include <cmath>
#include <string>
#include <vector>

#include "agdds/arm_sim/grasp_outcome.hpp"
#include "agdds/arm_sim/scene.hpp"
#include "agdds/robot/joint_trajectory.hpp"
#include "agdds/robot/robot_description.hpp"
#include "agdds/robot/robot_model.hpp"

namespace agdds::arm_sim {

/// Finger travel of the panda_like hand: each finger 0 (closed) .. 0.04 m, opening = the sum.
constexpr double kFingerStrokeM = 0.04;

/// A grasp: the pose of the tool-centre-point frame (approach axis z, closing axis x) and how
/// wide the fingers open before the approach (clamped to the stroke).
struct GraspCandidate {
  Pose world_T_tcp = Pose::Identity();
  double opening_m = 2 * kFingerStrokeM;
  /// Each finger's position at that opening (half of it, at most the stroke).
  double finger_q_m() const { return opening_m < 2 * kFingerStrokeM ? 0.5 * opening_m : kFingerStrokeM; }
};

/// Pre-shaped opening for an object `width_m` thick between the fingers: width + margin, at most
/// the full stroke; the full stroke when the width is unknown (<= 0). Narrower fingers sweep less
/// of the clutter around the target on the way in.
double preshape_opening(double width_m, double margin_m = 0.02);

struct GraspTrialOptions {
  std::string hand_link = "panda_hand";
  std::string tcp_link = "panda_tcp";
  std::string finger_joints[2] = {"panda_finger_joint1", "panda_finger_joint2"};
  double pregrasp_m = 0.05;
  double lift_m = 0.10;
  double finger_force_n = 20.0;  ///< closing force limit per finger
  double finger_friction = 1.0;
  /// Friction transition velocity: a held object creeps at about this speed (1 mm in the 0.3 s
  /// hold at 3e-3). 1e-3 m/s and accuracy 1e-2 gave the same outcomes on pile grasps at half
  /// the speed (docs/arm_sim.md).
  double transition_velocity_mps = 3e-3;
  double accuracy = 3e-2;  ///< CPodes relative accuracy
  /// Quads per face edge of the hand's box contact meshes (pads, palm): 2 gave the same outcomes
  /// on 6 pile grasps as the default ~1.5 cm quads (4 per pad edge, 8 on the palm) at 1.7x the
  /// speed; 1 was slower again (rougher contact, smaller steps). 0 = the default.
  int hand_box_divisions = 2;
  /// How the other objects of a cluttered scene take part (the cost of mesh contact grows steeply
  /// with the number of free bodies: CPodes' finite-difference Jacobians over all of them).
  ///  - kTargetOnly: free bodies are the target and objects resting on it; objects touching a free
  ///    one (bounding spheres closer than `support_margin_m`) are fixed obstacles and supports
  ///    (contact surfaces on Ground: no cost against the table or each other); the rest are left
  ///    out. The hand cannot push a neighbour aside: conservative in tight clutter.
  ///  - kHandPath: also free: objects with a mesh vertex within `free_margin_m` of the bounds of
  ///    one of the hand's collision shapes (fingers open) along its path (pregrasp -> grasp ->
  ///    lift). Tens of seconds per trial in a 10-object pile.
  ///  - kAllFree: every object free (the reference; minutes per trial in a 10-object pile).
  enum class Clutter { kTargetOnly, kHandPath, kAllFree };
  Clutter clutter = Clutter::kTargetOnly;
  double free_margin_m = 0.01;
  double support_margin_m = 0.01;
  /// Stop once the outcome cannot change: after closing when the fingers closed on nothing (Fail
  /// if the target did not move, else Drop), and during the lift when fingers that held
  /// something close on nothing (Drop).
  bool stop_when_decided = true;
  /// Integrator steps a trial may take before it stops and is judged where it stands (0: no
  /// limit). A contact that jams can shrink CPodes' steps until a trial runs for hours (seen once
  /// in a benchmark: an arm trial of pile seed 87 still running after 5 min); a count, not a
  /// clock, so the outcome is the same on every machine.
  int max_integrator_steps = 20000;
};


struct GraspTrialResult {
  GraspOutcome outcome = GraspOutcome::kFail;
  double final_width_m = 0.0;     ///< finger opening at the end
  double closed_width_m = 0.0;    ///< finger opening after closing, before the lift
  double target_lift_m = 0.0;     ///< target centre height gain at the end
  double target_max_displacement_m = 0.0;
  int lifted_other_id = -1;       ///< a non-target object that ended lifted, or -1
  /// Contact facts after closing (before the lift): fingers (0-2) touching the target, and ids of
  /// other objects the hand (palm or fingers) touched then.
  int fingers_on_target = 0;
  std::vector<int> touched_other_ids;
  int free_objects = 0;           ///< objects simulated as free bodies
  int support_objects = 0;        ///< objects kept as fixed supports
  double simulated_s = 0.0;
  double cpu_s = 0.0;
  int integrator_steps = 0;       ///< CPodes steps taken
  bool step_budget_hit = false;   ///< stopped at max_integrator_steps
  /// Full arm only: largest |q_desired - q| of an arm joint (contact pushing the arm off its path).
  double max_tracking_error_rad = 0.0;
  std::string detail;
  /// End state (pictures): object poses indexed like scene.objects, the hand pose and the opening
  /// of each finger.
  std::vector<Pose> final_world_T_object;
  Pose final_world_T_hand = Pose::Identity();
  double final_finger_q_m[2] = {0.0, 0.0};
  Eigen::VectorXd final_q;        ///< full arm only: the arm's configuration at the end (RobotModel q order)
};

/// The trial's schedule, seconds from the start at the pregrasp: approach until t_approach, close
/// until t_close, lift until t_lift, hold until t_end. The set points below are for the 10 ms
/// tick ending at t; the trial's system (hand or arm, objects) is built apart from them.
struct GraspSchedule {
  static constexpr double t_approach = 0.3, t_close = 0.6, t_lift = 1.0, t_end = 1.3;
  static constexpr double tick_s = 0.01;

  /// Where the floating hand should be, in F (the frame at the grasp, with the grasp's axes):
  /// from the pregrasp to the grasp at constant speed, still while closing, up by `lift_F` at
  /// constant speed, then held; velocity fed forward.
  struct HandSetPoint {
    Eigen::Vector3d position_F;
    Eigen::Vector3d velocity_F;
  };
  static HandSetPoint floating_hand(double t, const Eigen::Vector3d& pregrasp_F, const Eigen::Vector3d& lift_F) {
    if (t <= t_approach) return {pregrasp_F * (1.0 - t / t_approach), -pregrasp_F / t_approach};
    if (t <= t_close) return {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    if (t <= t_lift) return {lift_F * ((t - t_close) / (t_lift - t_close)), lift_F / (t_lift - t_close)};
    return {lift_F, Eigen::Vector3d::Zero()};
  }
  /// Each finger's goal: open until the approach ends, then closed (force-limited).
  static double finger_goal(double t, double open_m) { return t > t_approach ? 0.0 : open_m; }
  /// The full arm starts its lift trajectory in the first tick after closing.
  static bool arm_lift_starts(double t) { return t > t_close + 1e-9 && t <= t_close + tick_s + 1e-9; }
  /// The tick whose end is the moment of closing (contact facts are read there).
  static bool closing_tick(double t) { return std::abs(t - t_close) < 0.5 * tick_s; }
};

/// Joint paths of the full arm for one grasp, from IK along the approach line and the lift.
struct ArmGraspPlan {
  Eigen::VectorXd q_pregrasp;       ///< RobotModel q order, fingers open
  robot::JointTrajectory approach;  ///< pregrasp -> grasp at constant speed over the approach phase
  robot::JointTrajectory lift;      ///< grasp -> lifted at constant speed over the lift phase
  /// Joint waypoints of a straight descent along the approach axis from `descent_m` farther back
  /// down to the pregrasp (1 cm apart): a way into clutter when the direct move is blocked. Empty
  /// when IK has no continuous solution there.
  std::vector<Eigen::VectorXd> descent;
  std::string reason;               ///< why there is no plan
  bool ok() const { return !approach.empty() && !lift.empty(); }
};

/// Solves IK for the tcp at the pregrasp (from q_seed and a few random seeds), then along the
/// approach and the lift in 1 cm steps, each from the previous solution. No plan (reason set) when
/// a pose is unreachable or the solution jumps between IK branches (> 0.2 rad between steps).
ArmGraspPlan plan_arm_grasp(const robot::RobotModel& model, const Eigen::VectorXd& q_seed, const GraspCandidate& grasp,
                            const GraspTrialOptions& options = {}, double descent_m = 0.10);

/// The scene as a trial left it: its objects at result.final_world_T_object (pictures).
Scene scene_after_trial(const Scene& scene, const GraspTrialResult& result);

/// Runs one trial. Preconditions: the scene has a target; the description has the hand, tcp and
/// finger joints named in options. Throws std::invalid_argument otherwise, for a non-rigid pose or
/// an opening that is not positive.
GraspTrialResult run_floating_grasp_trial(const Scene& scene, const robot::RobotDescription& robot,
                                          const GraspCandidate& grasp, const GraspTrialOptions& options = {});

/// The same trial executed by the whole arm along `plan` (from plan_arm_grasp for `grasp`): it
/// starts at rest at plan.q_pregrasp. Throws std::invalid_argument when the plan is not ok().
GraspTrialResult run_arm_grasp_trial(const Scene& scene, const robot::RobotModel& model, const ArmGraspPlan& plan,
                                     const GraspCandidate& grasp, const GraspTrialOptions& options = {});

}  // namespace agdds::arm_sim
