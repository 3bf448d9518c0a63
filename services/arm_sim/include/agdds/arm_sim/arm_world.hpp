#pragma once
// The arm_sim world as the service sees it, without DDS: the current scene, the arm's joint
// configuration, and the wrist camera. Requests become calls here; what a request can get wrong
// (before any scene, outside the workspace, an unknown target) comes back as a Failure with the
// reply status; broken preconditions of tools (an empty scene given to set_scene) throw.

#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "agdds/arm_sim/arm_motion.hpp"
#include "agdds/arm_sim/grasp_trial.hpp"
#include "agdds/arm_sim/rgbd_renderer.hpp"
#include "agdds/arm_sim/scene.hpp"
#include "agdds/arm_sim/scene_rendering.hpp"
#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/expected/expected.hpp"
#include "agdds/robot/camera_reach.hpp"
#include "agdds/robot/collision_check.hpp"
#include "agdds/robot/robot_model.hpp"

namespace agdds::arm_sim {

struct WorldConfig {
  std::string urdf_path;                      ///< the arm (must have links camera_link, panda_tcp)
  camera::PinholeCamera camera = camera::PinholeCamera::from_horizontal_fov(320, 240, 1.5707963267948966);
  DepthNoise depth_noise;                     ///< std 0 = noise-free depth
  bool render_robot = true;                   ///< the arm appears in its own camera images
  double max_reach_m = 1.0;                   ///< camera poses farther from the base are refused early
  /// Clearance the arm keeps from objects and the table on its paths; the hand (palm, fingers,
  /// camera) may come as close as touching, since grasps approach objects on purpose.
  double arm_clearance_m = 0.01;
  double velocity_fraction = 0.5;   ///< of the URDF joint velocity limits, for every move
  double max_acceleration = 3.0;    ///< rad/s^2
  /// Settled scenes kept by reset(), newest first: a benchmark that runs every policy on the same
  /// seed settles each scene once (settling is deterministic, so a kept scene is the same scene).
  std::size_t scene_cache_size = 16;
  /// Settled scenes on disk (SceneOptions::cache_dir): a seed settles once per machine. Empty: none.
  std::string scene_cache_dir;
  /// Polled during long work (settling a scene): true ends it with a Failure (the service passes
  /// its shutdown flag, so SIGTERM during settling stops within a fraction of a second).
  std::function<bool()> cancelled;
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
  double motion_time_s = 0;      ///< simulated duration of the move (0 when not reached)
  bool via_retreat = false;      ///< the direct path was blocked: the arm went through the ready configuration
};

struct GraspExecution {
  int executed_index = -1;        ///< -1: none reachable (or the list was empty)
  GraspTrialResult trial;         ///< valid when executed_index >= 0
  ArmGraspPlan plan;              ///< the executed candidate's joint paths
  std::string reason;             ///< why nothing ran
  std::vector<std::string> skipped;  ///< why each earlier candidate was passed over
  double transit_s = 0;           ///< simulated move from the current configuration to the pregrasp
  double simulated_s = 0;         ///< transit + grasp trial
  double wall_s = 0;              ///< of the whole request (planning included)
};

/// How the arm would execute one grasp: its joint paths for the grasp, and a collision-free path
/// from the current configuration to the pregrasp.
struct ArmExecutionPlan {
  ArmGraspPlan grasp;
  std::vector<Eigen::VectorXd> transit;  ///< joint waypoints, current configuration first
};

class ArmWorld {
 public:
  explicit ArmWorld(WorldConfig config);
  ~ArmWorld();

  /// Builds and settles a new seeded scene. `target_id` -1 keeps the generator's choice; another
  /// id must exist in the scene (NOT_FOUND otherwise); num_objects outside 1..30 is INVALID_ARGUMENT.
  /// The pointer stays valid until the next reset/set_scene.
  Expected<const Scene*> reset(SceneKind kind, uint32_t seed, int num_objects, int target_id);
  /// Where the last reset's scene came from ("kept in memory", "settled-scene cache" or "settled"),
  /// and why the disk cache could not be used, if it could not (empty otherwise).
  const std::string& last_scene_source() const { return last_scene_source_; }
  const std::string& last_cache_problem() const { return last_cache_problem_; }
  /// Takes a scene built elsewhere (tools that generated it already); the arm goes to the ready
  /// configuration. Precondition (throws std::invalid_argument / std::out_of_range): the scene has
  /// objects and its target.
  const Scene& set_scene(Scene scene);

  /// Moves the wrist camera to world_T_camera: inverse kinematics, a collision-checked joint path
  /// (direct, or through the ready configuration when the direct one is blocked), simulated by the
  /// joint-controlled arm; renders a frame at the pose reached when `capture`. The arm keeps its
  /// configuration when the pose or every path is unreachable (result.reason says which).
  /// Failure: FAILED_PRECONDITION before any scene, INVALID_ARGUMENT outside the workspace.
  Expected<CameraMoveResult> move_camera(const Pose& world_T_camera, bool capture);

  /// Executes the first candidate (tcp pose, finger opening) the arm can run: IK along the approach and the
  /// lift (plan_arm_grasp), a collision-free path from the current configuration to the pregrasp,
  /// and the arm's links clear of the scene along the approach and the lift. The move to the
  /// pregrasp is simulated (arm only), then the grasp by the whole arm in the scene's contact
  /// physics (run_arm_grasp_trial) on a copy of the scene: afterwards the scene and the arm are
  /// as they were. Failure: FAILED_PRECONDITION before any scene.
  Expected<GraspExecution> execute_grasp(const std::vector<GraspCandidate>& candidates, double lift_m);

  /// What execute_grasp checks for one candidate, without running it: its plan and transit, or an
  /// UNREACHABLE Failure saying why (unreachable, a blocked path, the arm hitting the scene along
  /// the approach or lift); FAILED_PRECONDITION before any scene. Cheap (IK and geometric checks,
  /// ~10-50 ms): e.g. to mark labels the arm can execute.
  Expected<ArmExecutionPlan> plan_grasp(const GraspCandidate& candidate, double lift_m) const;

  /// Renders the current scene from any pose (pictures, tests); does not move the arm.
  /// Precondition (throws std::logic_error): a scene was set.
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
  std::unique_ptr<robot::CameraReach> reach_;  ///< the workspace test and the camera IK (shared with view selection)
  Eigen::VectorXd q_;
  std::optional<Scene> scene_;
  struct SettledScene {
    SceneKind kind;
    uint32_t seed;
    int object_count;
    Scene scene;
  };
  std::string last_scene_source_, last_cache_problem_;
  std::deque<SettledScene> settled_;  ///< scene_cache_size most recent generated scenes
  /// The scene's objects and table as obstacles: with the arm's clearance, and touching only.
  std::optional<robot::CollisionChecker> clearance_check_, touch_check_;
  std::vector<std::string> arm_links_, hand_links_;  ///< links outside / inside the hand subtree

  /// q with the fingers where they are now (moves do not open or close them).
  Eigen::VectorXd with_current_fingers(Eigen::VectorXd q) const;
  /// The joint path timed at the configured speed and simulated by the joint-controlled arm.
  ArmMotionResult simulate_move(std::vector<Eigen::VectorXd> path) const;
  /// The first collision on the joint path (arm links with clearance, hand links touching), or free.
  robot::CollisionReport check_path(const std::vector<Eigen::VectorXd>& waypoints) const;
  /// A collision-free path from q_ to q: direct or through the ready configuration; empty with
  /// `why` set when both are blocked.
  std::vector<Eigen::VectorXd> free_path_to(const Eigen::VectorXd& q, std::string* why) const;
};

}  // namespace agdds::arm_sim
