#pragma once
// The arm_sim world as the service sees it, without DDS: the current scene, the arm's joint
// configuration, and the wrist camera. Requests become calls here; failures are WorldError with a
// kind the adapter maps to a reply status.

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "agdds/arm_sim/grasp_trial.hpp"
#include "agdds/arm_sim/rgbd_renderer.hpp"
#include "agdds/arm_sim/scene.hpp"
#include "agdds/arm_sim/scene_rendering.hpp"
#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/robot/robot_model.hpp"

namespace agdds::arm_sim {

class WorldError : public std::runtime_error {
 public:
  enum class Kind { kInvalidArgument, kNotFound, kFailedPrecondition, kUnreachable };
  WorldError(Kind kind, const std::string& reason) : std::runtime_error(reason), kind_(kind) {}
  Kind kind() const { return kind_; }

 private:
  Kind kind_;
};

struct WorldConfig {
  std::string urdf_path;                      ///< the arm (must have links camera_link, panda_tcp)
  camera::PinholeCamera camera = camera::PinholeCamera::from_horizontal_fov(320, 240, 1.5707963267948966);
  DepthNoise depth_noise;                     ///< std 0 = noise-free depth
  bool render_robot = true;                   ///< the arm appears in its own camera images
  double max_reach_m = 1.0;                   ///< camera poses farther from the base are refused early
};

enum class SceneKind { kPile, kPacked, kSingle };

struct CameraMoveResult {
  bool reached = false;
  Pose achieved_world_T_camera = Pose::Identity();
  double position_error_m = 0;
  double rotation_error_rad = 0;
  Eigen::VectorXd q;
  std::string reason;            ///< why not reached
  std::optional<RgbdFrame> frame;
};

struct GraspExecution {
  int executed_index = -1;        ///< -1: none reachable (or the list was empty)
  GraspTrialResult trial;         ///< valid when executed_index >= 0
  std::string reason;             ///< why nothing ran
  double wall_s = 0;
};

class ArmWorld {
 public:
  explicit ArmWorld(WorldConfig config);
  ~ArmWorld();

  /// Builds and settles a new seeded scene. `target_id` -1 keeps the generator's choice; another
  /// id must exist in the scene (kNotFound otherwise). Throws WorldError on bad arguments.
  const Scene& reset(SceneKind kind, uint32_t seed, int num_objects, int target_id);

  /// Moves the wrist camera to world_T_camera by inverse kinematics (the arm keeps its previous
  /// configuration when the pose is unreachable) and renders a frame there when `capture`.
  /// Throws WorldError: kFailedPrecondition before any reset, kInvalidArgument outside the workspace.
  CameraMoveResult move_camera(const Pose& world_T_camera, bool capture);

  /// Executes the first candidate (world_T_tcp) whose grasp and pregrasp poses (5 cm back along
  /// the approach axis) the arm reaches by IK. The grasp itself runs as a floating-gripper trial
  /// in the scene's contact physics (the hand without the arm; see grasp_trial.hpp) on a copy of
  /// the scene, so the scene stays as it was. Throws WorldError before any reset.
  GraspExecution execute_grasp(const std::vector<Pose>& candidates, double lift_m);

  /// Renders the current scene from any pose (pictures, tests); does not move the arm.
  RgbdFrame render(const Pose& world_T_camera) const;

  const Scene* scene() const { return scene_ ? &*scene_ : nullptr; }
  const camera::PinholeCamera& camera() const { return config_.camera; }
  const Eigen::VectorXd& q() const { return q_; }
  Pose camera_pose() const;  ///< world_T_camera at the current configuration
  const robot::RobotModel& robot() const { return *robot_; }

 private:
  WorldConfig config_;
  std::unique_ptr<robot::RobotModel> robot_;
  std::unique_ptr<RobotAppearance> appearance_;
  int camera_link_ = -1;
  Eigen::VectorXd q_;
  std::optional<Scene> scene_;
};

/// The arm's "ready" configuration (Panda-like: elbow up, hand pointing down over the table).
Eigen::VectorXd ready_configuration(const robot::RobotModel& model);

}  // namespace agdds::arm_sim
