#include "episode_services.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>

#include "agdds/dds/time.hpp"

namespace agdds::orchestrator {
namespace {

using Clock = std::chrono::steady_clock;
dds::Millis ms(double seconds) { return dds::Millis(static_cast<long long>(seconds * 1000)); }
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

EpisodeServices::EpisodeServices(dds::Node& node, const ServiceTimeouts& timeouts)
    : node_(node),
      timeouts_(timeouts),
      status_(node, dds::topics::service_status(), nullptr, 4096),
      map_reader_(node, dds::topics::gaussian_map(), [this](const msg::GaussianMap& m) { maps_.add(m); }),
      fisher_reader_(node, dds::topics::fisher_diagonal(), [this](const msg::FisherDiagonal& f) { maps_.add(f); }),
      mapping_progress_(node, dds::topics::mapping_progress(), nullptr, 4096),
      frame_status_(node, dds::topics::frame_status(), nullptr, 1024),
      frames_(node, dds::topics::rgbd_frames(), nullptr, 8),
      scene_(node, dds::topics::scene_reset_request(), dds::topics::scene_reset_reply()),
      camera_(node, dds::topics::camera_move_request(), dds::topics::camera_move_reply()),
      grasps_(node, dds::topics::grasp_sample_request(), dds::topics::grasp_sample_reply()),
      views_(node, dds::topics::view_select_request(), dds::topics::view_select_reply()),
      execute_(node, dds::topics::grasp_execute_request(), dds::topics::grasp_execute_reply()),
      results_(node, dds::topics::episode_result()) {}

std::vector<std::string> EpisodeServices::running_services(dds::Millis wait) {
  std::map<std::string, bool> seen;
  const auto deadline = Clock::now() + wait;
  while (Clock::now() < deadline)
    if (auto s = status_.take(dds::Millis(100))) seen[s->service_name().to_string()] = s->state() != msg::SERVICE_STOPPING;
  std::vector<std::string> out;
  for (const auto& [name, up] : seen)
    if (up) out.push_back(name);
  return out;
}

template <class Req, class Rep>
Expected<Rep> EpisodeServices::call(dds::Client<Req, Rep>& client, const Req& request, const std::string& service,
                                    double timeout_s) {
  if (!client.wait_for_server(ms(timeouts_.discovery_s)))
    return Failure{msg::STATUS_INTERNAL, service + " is not running (no server matched within " +
                                             std::to_string(static_cast<int>(timeouts_.discovery_s)) + " s)"};
  auto r = client.call(request, ms(timeout_s));
  if (!r) return Failure{msg::STATUS_INTERNAL, service + ": " + r.error};
  if (!r.ok())
    return Failure{r.reply->reply().status(),
                   service + " refused (" + dds::to_string(r.reply->reply().status()) + "): " + r.reply->reply().reason().to_string()};
  return std::move(*r.reply);
}

Expected<msg::SceneDescription> EpisodeServices::reset_scene(const msg::SceneResetRequest& request) {
  const double asked_s = dds::to_seconds(dds::now_stamp());
  Expected<msg::SceneDescription> d = call(scene_, request, "arm_sim", timeouts_.scene_reset_s);
  // Maps held under this id are of an earlier scene (an id given again with --episode-id), and a
  // map stamped before the reset was asked for is one too, however late it arrives (mapping's
  // last map reaches a new reader when it matches). 1 s of slack for clocks of other hosts.
  if (d) {
    maps_.forget(request.episode_id().to_string());
    maps_not_before_s_[request.episode_id().to_string()] = asked_s - 1.0;
  }
  return d;
}

Expected<CapturedView> EpisodeServices::capture(const std::string& episode, std::uint32_t view_id,
                                                const msg::Pose& world_T_camera) {
  const auto t0 = Clock::now();
  msg::CameraMoveRequest move;
  move.episode_id(episode);
  move.view_id(view_id);
  move.target_camera_pose(world_T_camera);
  move.capture(true);
  Expected<msg::CameraMoveReply> reply = call(camera_, move, "arm_sim", timeouts_.camera_move_s);
  if (!reply) return reply.failure();
  if (!reply->reached()) return Failure::unreachable("arm_sim: view " + std::to_string(view_id) + " not reached");
  auto frame = frames_.wait_for(
      [&](const msg::RgbdFrame& f) { return f.view_id() == view_id && f.episode_id().to_string() == episode; },
      ms(timeouts_.frame_s));
  if (!frame)
    return Failure{msg::STATUS_INTERNAL, "arm_sim: the frame of view " + std::to_string(view_id) + " did not arrive within " +
                                             std::to_string(static_cast<int>(timeouts_.frame_s)) + " s"};
  return CapturedView{std::move(*reply), std::move(*frame), since(t0)};
}

Expected<msg_convert::MapVersion> EpisodeServices::wait_for_map(const std::string& episode,
                                                                const std::vector<std::uint32_t>& view_ids,
                                                                const std::function<void(const std::string&)>& on_progress) {
  const auto not_before = maps_not_before_s_.find(episode);
  auto covers_views = [&](const msg::GaussianMap& m) {
    if (m.episode_id().to_string() != episode) return false;
    if (not_before != maps_not_before_s_.end() && dds::to_seconds(m.header().stamp()) < not_before->second) return false;
    for (std::uint32_t id : view_ids)
      if (std::find(m.view_ids().begin(), m.view_ids().end(), id) == m.view_ids().end()) return false;
    return true;
  };
  const auto deadline = Clock::now() + ms(timeouts_.mapping_s);
  std::uint32_t last_step_reported = 0;
  std::optional<msg_convert::MapVersion> found;
  while (!found && Clock::now() < deadline) {
    found = maps_.wait_latest(episode, covers_views, dds::Millis(200));
    for (const auto& st : frame_status_.take_all()) {
      if (st.episode_id().to_string() != episode || st.accepted()) continue;
      if (std::find(view_ids.begin(), view_ids.end(), st.view_id()) == view_ids.end()) continue;
      return Failure::invalid_argument("mapping rejected view " + std::to_string(st.view_id()) + ": " + st.reason().to_string());
    }
    for (const auto& p : mapping_progress_.take_all()) {
      if (p.episode_id().to_string() != episode) continue;
      if (p.step() == p.total_steps() || p.step() >= last_step_reported + 250) {
        last_step_reported = p.step() == p.total_steps() ? 0 : p.step();
        char line[160];
        std::snprintf(line, sizeof(line), "mapping: map v%llu step %u/%u, loss %.4f, %u Gaussians",
                      static_cast<unsigned long long>(p.map_version()), p.step(), p.total_steps(), p.loss(),
                      p.num_gaussians());
        on_progress(line);
      }
    }
  }
  if (!found)
    return Failure{msg::STATUS_INTERNAL, "mapping: no map of the captured views within " +
                                             std::to_string(static_cast<int>(timeouts_.mapping_s)) + " s"};
  // The mapping service publishes H_D before the map, so it is normally there already.
  if (!found->fisher) found->fisher = maps_.wait_fisher(episode, found->map.map_version(), dds::Millis(5000));
  if (!found->fisher)
    return Failure{msg::STATUS_INTERNAL, "mapping: map v" + std::to_string(found->map.map_version()) + " came without its H_D"};
  return std::move(*found);
}

Expected<msg::GraspSet> EpisodeServices::sample_grasps(const msg::GraspSampleRequest& request) {
  return call(grasps_, request, "inference", timeouts_.inference_s);
}

Expected<msg::ViewSelectReply> EpisodeServices::select_view(const msg::ViewSelectRequest& request) {
  return call(views_, request, "view_selection", timeouts_.view_selection_s);
}

Expected<msg::GraspOutcome> EpisodeServices::execute_grasp(const msg::GraspExecuteRequest& request) {
  return call(execute_, request, "arm_sim", timeouts_.grasp_execution_s);
}

}  // namespace agdds::orchestrator
