#include "arm_world.hpp"

#include <chrono>
#include <cmath>

#include "agdds/arm_sim/scene_generation.hpp"
#include "agdds/robot/inverse_kinematics.hpp"

namespace agdds::arm_sim {

Eigen::VectorXd ready_configuration(const robot::RobotModel& model) {
  Eigen::VectorXd q = model.neutral_q();
  const double ready[7] = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};
  for (int j = 0; j < 7; ++j) {
    const std::string name = "panda_joint" + std::to_string(j + 1);
    try {
      q(model.q_index(name)) = ready[j];
    } catch (const std::out_of_range&) {
      // Another arm: keep its neutral configuration for this joint.
    }
  }
  return q;
}

ArmWorld::ArmWorld(WorldConfig config) : config_(std::move(config)) {
  if (const std::string why = config_.camera.validate(); !why.empty())
    throw std::invalid_argument("camera: " + why);
  robot_ = std::make_unique<robot::RobotModel>(robot::RobotModel::from_urdf_file(config_.urdf_path));
  appearance_ = std::make_unique<RobotAppearance>(*robot_);
  camera_link_ = robot_->description().link_index("camera_link");
  q_ = ready_configuration(*robot_);
}

ArmWorld::~ArmWorld() = default;

const Scene& ArmWorld::reset(SceneKind kind, uint32_t seed, int num_objects, int target_id) {
  if (num_objects < 1 || num_objects > 30)
    throw WorldError(WorldError::Kind::kInvalidArgument,
                     "num_objects must be in 1..30, got " + std::to_string(num_objects));
  SceneOptions opts;
  opts.object_count = kind == SceneKind::kSingle ? 1 : num_objects;
  Scene s = kind == SceneKind::kPile ? generate_pile_scene(seed, opts) : generate_packed_scene(seed, opts);
  if (kind == SceneKind::kSingle) s.kind = "single";
  if (s.objects.empty()) throw WorldError(WorldError::Kind::kFailedPrecondition, "the generated scene is empty");
  if (target_id >= 0) {
    bool found = false;
    for (const auto& o : s.objects) found = found || o.id == target_id;
    if (!found)
      throw WorldError(WorldError::Kind::kNotFound, "target_object_id " + std::to_string(target_id) +
                                                        " is not in the scene (it has " +
                                                        std::to_string(s.objects.size()) + " objects)");
    s.target_id = target_id;
  }
  scene_ = std::move(s);
  q_ = ready_configuration(*robot_);
  return *scene_;
}

Pose ArmWorld::camera_pose() const { return robot_->link_pose(q_, camera_link_); }

RgbdFrame ArmWorld::render(const Pose& world_T_camera) const {
  if (!scene_) throw WorldError(WorldError::Kind::kFailedPrecondition, "no scene yet: send a scene reset first");
  SceneRenderOptions opts;
  if (config_.render_robot) {
    opts.robot = appearance_.get();
    opts.robot_q = q_;
  }
  opts.noise = config_.depth_noise;
  return render_scene(*scene_, config_.camera, world_T_camera, opts);
}

CameraMoveResult ArmWorld::move_camera(const Pose& world_T_camera, bool capture) {
  if (!scene_) throw WorldError(WorldError::Kind::kFailedPrecondition, "no scene yet: send a scene reset first");
  const double reach = world_T_camera.translation().norm();
  if (reach > config_.max_reach_m || world_T_camera.translation().z() < scene_->table.top_z_m)
    throw WorldError(WorldError::Kind::kInvalidArgument,
                     "camera position (" + std::to_string(world_T_camera.translation().x()) + ", " +
                         std::to_string(world_T_camera.translation().y()) + ", " +
                         std::to_string(world_T_camera.translation().z()) +
                         ") is outside the workspace (within " + std::to_string(config_.max_reach_m) +
                         " m of the base, above the table)");
  robot::IkOptions ik;
  ik.initial_q = q_;
  const robot::IkResult r = robot::solve_ik(*robot_, camera_link_, world_T_camera, ik);
  CameraMoveResult out;
  out.reached = r.reachable;
  out.position_error_m = r.position_error_m;
  out.rotation_error_rad = r.rotation_error_rad;
  if (!r.reachable) {
    out.reason = r.reason;
    out.q = q_;
    out.achieved_world_T_camera = camera_pose();
    return out;
  }
  q_ = r.q;
  out.q = q_;
  out.achieved_world_T_camera = camera_pose();
  if (capture) out.frame = render(out.achieved_world_T_camera);
  return out;
}

GraspExecution ArmWorld::execute_grasp(const std::vector<Pose>& candidates, double lift_m) {
  if (!scene_) throw WorldError(WorldError::Kind::kFailedPrecondition, "no scene yet: send a scene reset first");
  const auto t0 = std::chrono::steady_clock::now();
  GraspExecution out;
  if (candidates.empty()) {
    out.reason = "the candidate list is empty";
    return out;
  }
  const int tcp = robot_->description().link_index("panda_tcp");
  GraspTrialOptions trial;
  if (lift_m > 0) trial.lift_m = lift_m;
  int unreachable = 0;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const Pose& g = candidates[i];
    Pose pregrasp = g;
    pregrasp.translation() -= trial.pregrasp_m * g.linear().col(2);
    robot::IkOptions ik;
    ik.initial_q = q_;
    ik.random_seeds = 6;  // many candidates may be tried: keep each check short
    const auto pre = robot::solve_ik(*robot_, tcp, pregrasp, ik);
    if (!pre.reachable) {
      ++unreachable;
      continue;
    }
    ik.initial_q = pre.q;
    const auto at = robot::solve_ik(*robot_, tcp, g, ik);
    if (!at.reachable) {
      ++unreachable;
      continue;
    }
    out.executed_index = static_cast<int>(i);
    out.trial = run_floating_grasp_trial(*scene_, robot_->description(), GraspCandidate{g}, trial);
    break;
  }
  if (out.executed_index < 0)
    out.reason = "none of the " + std::to_string(candidates.size()) + " candidates is reachable (grasp and pregrasp by IK)";
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace agdds::arm_sim
