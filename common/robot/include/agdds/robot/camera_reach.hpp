#pragma once
// Can the arm bring its wrist camera to a pose? The one check arm_sim (ArmWorld::move_camera, its
// early refusal) and view selection (which candidate views are reachable) share, so that a view
// the selector calls reachable is one arm_sim does not refuse up front:
//  1. the workspace: the camera within max_reach_m of the base and not below the table top;
//  2. inverse kinematics of the camera link (solve_ik, deterministic for the options);
//  3. (reason() only, when check_table) the configuration found keeps every link above the table.
// arm_sim then also checks the objects and the path to the pose; those need the scene's meshes and
// the arm's current configuration, which a view selector does not have.
//
// Cost (test_robot prints it, CameraReachTiming): a reachable pose costs one IK solve that
// usually converges from the first seeds; an unreachable one within the reach bound tries every
// seed (17 x 150 iterations). Not thread-safe (one RobotModel inside): one CameraReach per thread.

#include <Eigen/Core>
#include <memory>
#include <string>

#include "agdds/robot/collision_check.hpp"
#include "agdds/robot/inverse_kinematics.hpp"
#include "agdds/robot/robot_model.hpp"

namespace agdds::robot {

struct CameraReachSettings {
  std::string camera_link = "camera_link";  ///< arm_sim's wrist camera (optical frame)
  double table_z_m = 0.0;                   ///< table top height (arm_sim's scenes: 0)
  double max_reach_m = 1.0;                 ///< farther camera positions are outside the workspace
  IkOptions ik;                             ///< initial_q empty: panda_ready_q of the model
  /// reason(): refuse configurations with a link below table_z_m + table_margin_m (the base
  /// excepted), arm_sim's check of the arm at the camera pose against the table.
  bool check_table = true;
  double table_margin_m = 0.005;
};

/// The Panda-like arm's "ready" configuration (elbow up, hand pointing down over the table;
/// joints panda_joint1..7; other joints keep neutral_q). arm_sim starts every scene there.
Eigen::VectorXd panda_ready_q(const RobotModel& model);

class CameraReach {
 public:
  /// Loads the arm from `urdf_path`. Throws std::runtime_error / std::invalid_argument on a URDF
  /// that does not load, std::out_of_range when it has no settings.camera_link, and
  /// std::invalid_argument on a non-finite table height or max_reach_m <= 0.
  explicit CameraReach(const std::string& urdf_path, CameraReachSettings settings = {});
  ~CameraReach();
  CameraReach(CameraReach&&) noexcept;
  CameraReach& operator=(CameraReach&&) noexcept;

  /// "" when the camera can be brought to world_T_camera (OpenCV optical frame of camera_link,
  /// world = robot base frame), else one of a few fixed reasons (so that a selection can count
  /// them): kOutsideWorkspace, kNoIkSolution, kHitsTable, "the pose is not a rigid transform".
  std::string reason(const Pose& world_T_camera) const;

  /// Step 1 with the position in the text (arm_sim's INVALID_ARGUMENT reason), or "".
  std::string workspace_reason(const Pose& world_T_camera) const;
  /// Step 2 from `initial_q` (empty: settings.ik.initial_q, or panda_ready_q when that is empty).
  IkResult solve(const Pose& world_T_camera, const Eigen::VectorXd& initial_q = {}) const;

  /// Table height for later checks (arm_sim: the scene's; view selection: the episode's).
  void set_table_z(double table_z_m);
  const CameraReachSettings& settings() const { return settings_; }
  const RobotModel& model() const { return *model_; }
  int camera_link() const { return camera_link_; }

  static constexpr const char* kOutsideWorkspace = "outside the workspace (beyond the reach radius or below the table)";
  static constexpr const char* kNoIkSolution = "no inverse kinematics solution within the joint limits";
  static constexpr const char* kHitsTable = "the arm would hit the table at that configuration";

 private:
  CameraReachSettings settings_;
  std::unique_ptr<RobotModel> model_;
  int camera_link_ = -1;
  Eigen::VectorXd seed_q_;
  std::unique_ptr<CollisionChecker> table_check_;  ///< no obstacles, only the table half-space
};

}  // namespace agdds::robot
