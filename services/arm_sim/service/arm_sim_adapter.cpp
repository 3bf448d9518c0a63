#include "arm_sim_adapter.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>

#include "agdds/dds/time.hpp"
#include "agdds/msg_convert/convert.hpp"
#include "agdds/msg_convert/frame_convert.hpp"
#include "agdds/msg_convert/validate.hpp"

namespace agdds::arm_sim {

ArmSimAdapter::ArmSimAdapter(dds::ServiceRuntime& runtime, WorldConfig config)
    : world_(std::move(config)),
      frames_(runtime.node(), dds::topics::rgbd_frames()),
      episode_scene_(runtime.node(), dds::topics::episode_scene()) {
  runtime.describe_with([this] { return describe(); });
  runtime.serve<msg::SceneResetRequest, msg::SceneDescription>(
      dds::topics::scene_reset_request(), dds::topics::scene_reset_reply(),
      [this](const msg::SceneResetRequest& r) { return on_scene_reset(r); });
  runtime.serve<msg::CameraMoveRequest, msg::CameraMoveReply>(
      dds::topics::camera_move_request(), dds::topics::camera_move_reply(),
      [this](const msg::CameraMoveRequest& r) { return on_camera_move(r); });
  runtime.serve<msg::GraspExecuteRequest, msg::GraspOutcome>(
      dds::topics::grasp_execute_request(), dds::topics::grasp_execute_reply(),
      [this](const msg::GraspExecuteRequest& r) { return on_grasp_execute(r); });
}

nlohmann::json ArmSimAdapter::describe() const {
  const auto& c = world_.camera();  // fixed at construction
  std::lock_guard<std::mutex> lock(episode_mutex_);
  return {{"camera", {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy}}},
          {"robot", world_.robot().description().name},
          {"dof", world_.robot().dof()},
          {"episode_id", episode_id_}};
}

Expected<void> ArmSimAdapter::check_episode(const std::string& episode_id) const {
  if (!world_.scene()) return Failure::failed_precondition("no scene yet: send a scene reset first");
  if (episode_id != episode_id_)
    return Failure::not_found("unknown episode '" + episode_id + "' (current: '" + episode_id_ + "')");
  return {};
}

Expected<msg::SceneDescription> ArmSimAdapter::on_scene_reset(const msg::SceneResetRequest& req) {
  using Rep = msg::SceneDescription;
  if (req.episode_id().size() == 0) return Failure::invalid_argument("episode_id is empty");
  SceneKind kind;
  switch (req.kind()) {
    case msg::SCENE_PILE: kind = SceneKind::kPile; break;
    case msg::SCENE_PACKED: kind = SceneKind::kPacked; break;
    case msg::SCENE_SINGLE: kind = SceneKind::kSingle; break;
    default: return Failure::invalid_argument("unknown scene kind " + std::to_string(static_cast<int>(req.kind())));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Expected<const Scene*> made = world_.reset(kind, req.seed(), static_cast<int>(req.num_objects()), req.target_object_id());
  if (!made) return made.failure();
  const Scene* scene = *made;
  {
    std::lock_guard<std::mutex> lock(episode_mutex_);
    episode_id_ = req.episode_id().to_string();
  }
  Rep rep;
  rep.episode_id(req.episode_id());
  rep.kind(req.kind());
  rep.seed(req.seed());
  rep.scene_hash(scene->pose_hash());
  rep.target_object_id(static_cast<uint32_t>(scene->target_id));
  rep.table_pose(msg_convert::to_msg(Pose(Eigen::Translation3d(0, 0, scene->table.top_z_m))));
  rep.workspace_min_m(msg_convert::to_msg(Eigen::Vector3d(scene->table.min_xy_m.x(), scene->table.min_xy_m.y(), scene->table.top_z_m)));
  rep.workspace_max_m(msg_convert::to_msg(Eigen::Vector3d(scene->table.max_xy_m.x(), scene->table.max_xy_m.y(), scene->table.top_z_m + 0.5)));
  for (const auto& o : scene->objects) {
    msg::SceneObject so;
    so.object_id(static_cast<uint32_t>(o.id));
    so.shape_family(family_name(o.model.family));
    so.pose(msg_convert::to_msg(o.world_T_object));
    so.mass_kg(o.model.mass_kg);
    so.friction(o.model.friction);
    // Extent: twice the bounding radius is an upper bound; use the mesh's axis-aligned box.
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
    for (const auto& v : o.model.render_mesh.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    so.extent_m(msg_convert::to_msg(Eigen::Vector3d(hi - lo)));
    rep.objects().push_back(so);
  }
  // The episode topic: the reply's ids make each reset a new episode for the EpisodeTracker.
  msg::SceneDescription announced = rep;
  announced.reply().status(msg::STATUS_OK);
  announced.reply().client_id(req.request().client_id());
  announced.reply().request_id(req.request().request_id());
  announced.reply().stamp(dds::now_stamp());
  episode_scene_.write(announced);
  if (!world_.last_cache_problem().empty()) spdlog::warn("settled-scene cache: {}", world_.last_cache_problem());
  spdlog::info("scene {} ({}, seed {}): {} objects, target {}, hash {:016x}, {:.2f} s ({})", episode_id_, scene->kind,
               req.seed(), scene->objects.size(), scene->target_id, scene->pose_hash(),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), world_.last_scene_source());
  return rep;
}

Expected<msg::CameraMoveReply> ArmSimAdapter::on_camera_move(const msg::CameraMoveRequest& req) {
  using Rep = msg::CameraMoveReply;
  if (auto ok = check_episode(req.episode_id().to_string()); !ok) return ok.failure();
  if (const std::string why = msg_convert::validate_pose(req.target_camera_pose()); !why.empty())
    return Failure::invalid_argument("target_camera_" + why);
  Expected<CameraMoveResult> moved = world_.move_camera(msg_convert::to_pose(req.target_camera_pose()), req.capture());
  if (!moved) return moved.failure();
  const CameraMoveResult& r = *moved;
  Rep rep;
  rep.episode_id(req.episode_id());
  rep.view_id(req.view_id());
  rep.reached(r.reached);
  rep.achieved_camera_pose(msg_convert::to_msg(r.achieved_world_T_camera));
  rep.position_error_m(r.position_error_m);
  rep.orientation_error_rad(r.rotation_error_rad);
  for (int i = 0; i < 7 && i < r.q.size(); ++i) rep.joint_positions_rad()[i] = r.q(i);
  rep.motion_time_s(r.motion_time_s);
  if (!r.reached) {
    spdlog::info("camera move {} view {}: not reached: {}", episode_id_, req.view_id(), r.reason);
    dds::set_failure(rep.reply(), Failure::unreachable("camera pose unreachable: " + r.reason));  // with the payload
    return rep;
  }
  spdlog::info("camera move {} view {}: reached{} in {:.2f} s simulated, off by {:.2f} mm", episode_id_, req.view_id(),
               r.via_retreat ? " through the ready configuration" : "", r.motion_time_s, 1000 * r.position_error_m);
  if (r.frame) {
    msg::RgbdFrame f = msg_convert::to_frame_msg(*r.frame, world_.camera(), r.achieved_world_T_camera);
    f.header().stamp(dds::now_stamp());
    f.header().seq(++frame_seq_);
    f.episode_id(req.episode_id());
    f.view_id(req.view_id());
    f.source_request_id(req.request().request_id());
    rep.frame_published(frames_.write(f));
  }
  return rep;
}

Expected<msg::GraspOutcome> ArmSimAdapter::on_grasp_execute(const msg::GraspExecuteRequest& req) {
  using Rep = msg::GraspOutcome;
  if (auto ok = check_episode(req.episode_id().to_string()); !ok) return ok.failure();
  if (!(std::isfinite(req.lift_height_m()) && req.lift_height_m() >= 0 && req.lift_height_m() <= 0.3))
    return Failure::invalid_argument("lift_height_m must be in [0, 0.3] (0: default 0.10 m)");
  std::vector<GraspCandidate> poses;
  for (size_t i = 0; i < req.candidates().size(); ++i) {
    const auto& g = req.candidates()[i];
    if (const std::string why = msg_convert::validate_pose(g.pose()); !why.empty())
      return Failure::invalid_argument("candidate " + std::to_string(i) + ": " + why);
    if (!std::isfinite(g.width_m()) || g.width_m() < 0)
      return Failure::invalid_argument("candidate " + std::to_string(i) + ": width_m must be finite and >= 0 (0: unknown)");
    // The fingers open to the predicted width + 2 cm (the full stroke when it is unknown).
    poses.push_back({msg_convert::to_pose(g.pose()), preshape_opening(g.width_m())});
  }
  Expected<GraspExecution> executed = world_.execute_grasp(poses, req.lift_height_m());
  if (!executed) return executed.failure();
  const GraspExecution& ex = *executed;
  Rep rep;
  rep.episode_id(req.episode_id());
  rep.executed_index(ex.executed_index);
  rep.wall_time_s(ex.wall_s);
  rep.lifted_object_id(-1);
  for (const auto& why : ex.skipped) spdlog::info("grasp {}: skipped {}", episode_id_, why);
  if (ex.executed_index < 0) {
    rep.outcome(msg::GRASP_INVALID);
    rep.details(dds::fit_reason(ex.reason));
    return rep;
  }
  const GraspTrialResult& t = ex.trial;
  rep.executed(req.candidates()[ex.executed_index]);
  rep.outcome(t.outcome == GraspOutcome::kSuccess ? msg::GRASP_SUCCESS
              : t.outcome == GraspOutcome::kDrop  ? msg::GRASP_DROP
                                                  : msg::GRASP_FAIL);
  rep.final_width_m(t.final_width_m);
  rep.target_contact(target_contacted(t.fingers_on_target, t.target_max_displacement_m));
  rep.lifted_object_id(t.outcome == GraspOutcome::kSuccess ? world_.scene()->target_id : t.lifted_other_id);
  rep.target_lift_m(t.target_lift_m);
  rep.sim_time_s(t.simulated_s);
  rep.transit_time_s(ex.transit_s);
  std::string details = "arm execution: " + t.detail;
  if (!ex.skipped.empty()) details += "; " + std::to_string(ex.skipped.size()) + " earlier candidate(s) skipped, first: " + ex.skipped.front();
  rep.details(dds::fit_reason(details));
  spdlog::info("grasp {}: candidate {} of {} -> {} ({}), width {:.1f} mm, lift {:.1f} mm, {:.2f} s simulated in {:.2f} s, {} integrator steps",
               episode_id_, ex.executed_index, poses.size(), outcome_name(t.outcome), t.detail,
               1000 * t.final_width_m, 1000 * t.target_lift_m, ex.simulated_s, ex.wall_s, t.integrator_steps);
  return rep;
}

}  // namespace agdds::arm_sim
