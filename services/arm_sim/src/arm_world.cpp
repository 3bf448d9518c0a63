#include "agdds/arm_sim/arm_world.hpp"

#include <chrono>
#include <algorithm>
#include <cmath>
#include <Eigen/Geometry>

#include "agdds/arm_sim/arm_motion.hpp"
#include "agdds/arm_sim/scene_generation.hpp"
#include "agdds/robot/inverse_kinematics.hpp"

namespace agdds::arm_sim {

ArmWorld::ArmWorld(WorldConfig config) : config_(std::move(config)) {
  if (const std::string why = config_.camera.validate(); !why.empty())
    throw std::invalid_argument("camera: " + why);
  robot_ = std::make_unique<robot::RobotModel>(robot::RobotModel::from_urdf_file(config_.urdf_path));
  appearance_ = std::make_unique<RobotAppearance>(*robot_);
  camera_link_ = robot_->description().link_index("camera_link");
  robot::CameraReachSettings reach;
  reach.camera_link = "camera_link";
  reach.max_reach_m = config_.max_reach_m;
  reach.check_table = false;  // move_camera checks the arm at the pose against the whole scene
  reach_ = std::make_unique<robot::CameraReach>(config_.urdf_path, reach);
  q_ = ready_configuration(*robot_);
  const auto& d = robot_->description();
  const std::vector<int> hand = d.subtree_links(d.link_index(GraspTrialOptions{}.hand_link));
  for (int l = 0; l < static_cast<int>(d.links.size()); ++l)
    (std::find(hand.begin(), hand.end(), l) != hand.end() ? hand_links_ : arm_links_).push_back(d.links[l].name);
}

ArmWorld::~ArmWorld() = default;

namespace {
const Failure kNoScene = Failure::failed_precondition("no scene yet: send a scene reset first");
}  // namespace

Expected<const Scene*> ArmWorld::reset(SceneKind kind, uint32_t seed, int num_objects, int target_id) {
  if (num_objects < 1 || num_objects > 30)
    return Failure::invalid_argument("num_objects must be in 1..30, got " + std::to_string(num_objects));
  SceneOptions opts;
  opts.object_count = kind == SceneKind::kSingle ? 1 : num_objects;
  opts.cancelled = config_.cancelled;
  opts.cache_dir = config_.scene_cache_dir;
  last_cache_problem_.clear();
  auto kept = std::find_if(settled_.begin(), settled_.end(), [&](const SettledScene& c) {
    return c.kind == kind && c.seed == seed && c.object_count == opts.object_count;
  });
  Scene s;
  if (kept != settled_.end()) {
    s = kept->scene;
    last_scene_source_ = "kept in memory";
  } else {
    SettleReport rep;
    try {
      s = kind == SceneKind::kPile ? generate_pile_scene(seed, opts, &rep) : generate_packed_scene(seed, opts, &rep);
    } catch (const SceneCancelled&) {
      return Failure{msg::STATUS_INTERNAL, "scene reset cancelled: arm_sim is stopping"};
    }
    last_scene_source_ = rep.from_cache ? "settled-scene cache" : "settled";
    last_cache_problem_ = rep.cache_problem;
    if (kind == SceneKind::kSingle) s.kind = "single";
    if (config_.scene_cache_size > 0) {
      settled_.push_front({kind, seed, opts.object_count, s});
      if (settled_.size() > config_.scene_cache_size) settled_.pop_back();
    }
  }
  if (s.objects.empty()) return Failure::failed_precondition("the generated scene is empty");
  if (target_id >= 0) {
    bool found = false;
    for (const auto& o : s.objects) found = found || o.id == target_id;
    if (!found)
      return Failure::not_found("target_object_id " + std::to_string(target_id) + " is not in the scene (it has " +
                                std::to_string(s.objects.size()) + " objects)");
    s.target_id = target_id;
  }
  return &set_scene(std::move(s));
}

const Scene& ArmWorld::set_scene(Scene scene) {
  if (scene.objects.empty()) throw std::invalid_argument("set_scene: the scene has no objects");
  (void)scene.object(scene.target_id);  // std::out_of_range without a target
  scene_ = std::move(scene);
  q_ = ready_configuration(*robot_);
  std::vector<robot::Obstacle> obstacles;
  for (const auto& o : scene_->objects)
    obstacles.push_back(robot::Obstacle::from_mesh(o.id, o.model.render_mesh, o.world_T_object));
  robot::CollisionOptions clearance;
  clearance.margin_m = config_.arm_clearance_m;
  clearance.table_z_m = scene_->table.top_z_m;
  reach_->set_table_z(scene_->table.top_z_m);
  robot::CollisionOptions touch = clearance;
  touch.margin_m = 0.0;
  touch.table_margin_m = 0.0;
  clearance_check_.reset();
  touch_check_.reset();
  clearance_check_.emplace(*robot_, obstacles, clearance);
  touch_check_.emplace(*robot_, std::move(obstacles), touch);
  return *scene_;
}

namespace {

GraspTrialOptions trial_options(double lift_m) {
  GraspTrialOptions trial;
  if (lift_m > 0) trial.lift_m = lift_m;
  return trial;
}

}  // namespace

Eigen::VectorXd ArmWorld::with_current_fingers(Eigen::VectorXd q) const {
  for (const auto& f : GraspTrialOptions{}.finger_joints) q[robot_->q_index(f)] = q_[robot_->q_index(f)];
  return q;
}

ArmMotionResult ArmWorld::simulate_move(std::vector<Eigen::VectorXd> path) const {
  return simulate_arm_motion(*robot_,
                             timed_joint_path(*robot_, std::move(path), config_.velocity_fraction, config_.max_acceleration));
}

robot::CollisionReport ArmWorld::check_path(const std::vector<Eigen::VectorXd>& waypoints) const {
  robot::CollisionReport r = clearance_check_->check_path(waypoints, arm_links_);
  if (!r.collides) r = touch_check_->check_path(waypoints, hand_links_);
  return r;
}

std::vector<Eigen::VectorXd> ArmWorld::free_path_to(const Eigen::VectorXd& q, std::string* why) const {
  const robot::CollisionReport direct = check_path({q_, q});
  if (!direct.collides) return {q_, q};
  // Through the ready configuration (hand high above the table), fingers as they are.
  const Eigen::VectorXd ready = with_current_fingers(ready_configuration(*robot_));
  if ((ready - q_).cwiseAbs().maxCoeff() < 1e-3) {  // already there: the same path
    *why = "the path is blocked: " + direct.describe();
    return {};
  }
  const robot::CollisionReport via = check_path({q_, ready, q});
  if (!via.collides) return {q_, ready, q};
  *why = "every path is blocked: directly, " + direct.describe() + "; through the ready configuration, " + via.describe();
  return {};
}

Pose ArmWorld::camera_pose() const { return robot_->link_pose(q_, camera_link_); }

RgbdFrame ArmWorld::render(const Pose& world_T_camera) const {
  if (!scene_) throw std::logic_error("ArmWorld::render before any scene");
  SceneRenderOptions opts;
  if (config_.render_robot) {
    opts.robot = appearance_.get();
    opts.robot_q = q_;
  }
  opts.noise = config_.depth_noise;
  return render_scene(*scene_, config_.camera, world_T_camera, opts);
}

Expected<CameraMoveResult> ArmWorld::move_camera(const Pose& world_T_camera, bool capture) {
  if (!scene_) return kNoScene;
  // The early refusal view selection shares (robot::CameraReach): the workspace, then IK from here.
  if (const std::string why = reach_->workspace_reason(world_T_camera); !why.empty()) return Failure::invalid_argument(why);
  const robot::IkResult r = reach_->solve(world_T_camera, q_);
  CameraMoveResult out;
  out.q = q_;
  out.achieved_world_T_camera = camera_pose();
  out.position_error_m = r.position_error_m;
  out.rotation_error_rad = r.rotation_error_rad;
  auto refuse = [&](const std::string& why) {
    out.reached = false;
    out.reason = why;
    return out;
  };
  if (!r.reachable) return refuse(r.reason);
  const Eigen::VectorXd goal = with_current_fingers(r.q);
  if (const robot::CollisionReport at = check_path({goal}); at.collides)
    return refuse("at the camera pose the arm would collide: " + at.describe());
  std::string why;
  std::vector<Eigen::VectorXd> path = free_path_to(goal, &why);
  if (path.empty()) return refuse(why);
  out.via_retreat = path.size() > 2;
  const ArmMotionResult motion = simulate_move(std::move(path));
  q_ = motion.q_final;
  out.reached = true;
  out.q = q_;
  out.motion_time_s = motion.simulated_s;
  out.achieved_world_T_camera = camera_pose();
  // Errors of the pose the simulated arm reached (IK tolerance plus tracking).
  out.position_error_m = (out.achieved_world_T_camera.translation() - world_T_camera.translation()).norm();
  out.rotation_error_rad =
      Eigen::AngleAxisd(out.achieved_world_T_camera.linear().transpose() * world_T_camera.linear()).angle();
  if (capture) out.frame = render(out.achieved_world_T_camera);
  return out;
}

Expected<ArmExecutionPlan> ArmWorld::plan_grasp(const GraspCandidate& g, double lift_m) const {
  if (!scene_) return kNoScene;
  ArmExecutionPlan out;
  out.grasp = plan_arm_grasp(*robot_, q_, g, trial_options(lift_m));
  if (!out.grasp.ok()) return Failure::unreachable(out.grasp.reason);
  const ArmGraspPlan& plan = out.grasp;
  std::string blocked;
  out.transit = free_path_to(plan.q_pregrasp, &blocked);
  if (out.transit.empty() && !plan.descent.empty()) {
    // Into clutter: to a point farther back on the approach line, then straight down it.
    const robot::CollisionReport down = check_path(plan.descent);
    std::string why_start;
    if (down.collides) {
      blocked += "; descending along the approach, " + down.describe();
    } else if (out.transit = free_path_to(plan.descent.front(), &why_start); !out.transit.empty()) {
      out.transit.insert(out.transit.end(), plan.descent.begin() + 1, plan.descent.end());
    } else {
      blocked += "; to the start of the descent along the approach: " + why_start;
    }
  }
  if (out.transit.empty()) return Failure::unreachable("to the pregrasp: " + blocked);
  // Along the approach and the lift only the arm's links are checked: the hand's contact with
  // the objects is what the trial simulates.
  std::vector<Eigen::VectorXd> grasp_path = plan.approach.waypoints();
  grasp_path.insert(grasp_path.end(), plan.lift.waypoints().begin() + 1, plan.lift.waypoints().end());
  if (const robot::CollisionReport c = clearance_check_->check_path(grasp_path, arm_links_); c.collides)
    return Failure::unreachable("approach and lift: " + c.describe());
  return out;
}

Expected<GraspExecution> ArmWorld::execute_grasp(const std::vector<GraspCandidate>& candidates, double lift_m) {
  if (!scene_) return kNoScene;
  const auto t0 = std::chrono::steady_clock::now();
  GraspExecution out;
  if (candidates.empty()) {
    out.reason = "the candidate list is empty";
    return out;
  }
  const GraspTrialOptions trial = trial_options(lift_m);
  for (size_t i = 0; i < candidates.size(); ++i) {
    const GraspCandidate& g = candidates[i];
    Expected<ArmExecutionPlan> plan = plan_grasp(g, lift_m);
    if (!plan) {
      out.skipped.push_back("candidate " + std::to_string(i) + ": " + plan.failure().reason);
      continue;
    }
    const ArmMotionResult move = simulate_move(std::move(plan->transit));
    out.executed_index = static_cast<int>(i);
    out.transit_s = move.simulated_s;
    out.trial = run_arm_grasp_trial(*scene_, *robot_, plan->grasp, g, trial);
    out.plan = plan->grasp;
    out.simulated_s = out.transit_s + out.trial.simulated_s;
    break;
  }
  if (out.executed_index < 0) {
    out.reason = "none of the " + std::to_string(candidates.size()) + " candidates can be executed";
    if (!out.skipped.empty()) out.reason += " (" + out.skipped.front() + (out.skipped.size() > 1 ? "; ..." : "") + ")";
  }
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace agdds::arm_sim
