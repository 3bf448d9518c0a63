#include "agdds/service_clients/service_clients.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <optional>

#include "agdds/dds/time.hpp"

namespace agdds::service_clients {
namespace {

using Clock = std::chrono::steady_clock;
dds::Millis ms(double seconds) { return dds::Millis(static_cast<long long>(seconds * 1000)); }
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr const char* kInterrupted = ": interrupted by ";

}  // namespace

Failure interrupted_failure(const std::string& service) {
  const int sig = dds::shutdown_signal();
  return Failure{msg::STATUS_INTERNAL,
                 service + kInterrupted + (sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a shutdown request")};
}

bool is_interrupted(const Failure& failure) {
  return failure.status == msg::STATUS_INTERNAL && failure.reason.find(kInterrupted) != std::string::npos;
}

ArmSimClient::ArmSimClient(dds::Node& node, const ServiceTimeouts& timeouts)
    : timeouts_(timeouts),
      frames_(node, dds::topics::rgbd_frames(), nullptr, 8),
      scene_(node, dds::topics::scene_reset_request(), dds::topics::scene_reset_reply()),
      camera_(node, dds::topics::camera_move_request(), dds::topics::camera_move_reply()),
      execute_(node, dds::topics::grasp_execute_request(), dds::topics::grasp_execute_reply()) {}

Expected<msg::SceneDescription> ArmSimClient::reset_scene(const msg::SceneResetRequest& request) {
  return call_service(scene_, request, "arm_sim", timeouts_.discovery_s, timeouts_.scene_reset_s, timeouts_.wait_while_busy);
}

Expected<msg::CameraMoveReply> ArmSimClient::move_camera(const msg::CameraMoveRequest& request) {
  return call_service(camera_, request, "arm_sim", timeouts_.discovery_s, timeouts_.camera_move_s, timeouts_.wait_while_busy);
}

Expected<CapturedView> ArmSimClient::capture(const std::string& episode, std::uint32_t view_id,
                                             const msg::Pose& world_T_camera) {
  const auto t0 = Clock::now();
  msg::CameraMoveRequest move;
  move.episode_id(episode);
  move.view_id(view_id);
  move.target_camera_pose(world_T_camera);
  move.capture(true);
  Expected<msg::CameraMoveReply> reply = move_camera(move);
  if (!reply) return reply.failure();
  if (!reply->reached()) return Failure::unreachable("arm_sim: view " + std::to_string(view_id) + " not reached");
  std::optional<msg::RgbdFrame> frame;
  for (const auto deadline = Clock::now() + ms(timeouts_.frame_s); !frame && Clock::now() < deadline;) {
    if (dds::shutdown_requested()) return interrupted_failure("arm_sim");
    frame = frames_.wait_for(
        [&](const msg::RgbdFrame& f) { return f.view_id() == view_id && f.episode_id().to_string() == episode; },
        dds::Millis(100));
  }
  if (!frame)
    return Failure{msg::STATUS_INTERNAL, "arm_sim: the frame of view " + std::to_string(view_id) + " did not arrive within " +
                                             std::to_string(static_cast<int>(timeouts_.frame_s)) + " s"};
  return CapturedView{std::move(*reply), std::move(*frame), since(t0)};
}

Expected<msg::GraspOutcome> ArmSimClient::execute_grasp(const msg::GraspExecuteRequest& request) {
  return call_service(execute_, request, "arm_sim", timeouts_.discovery_s, timeouts_.grasp_execution_s, timeouts_.wait_while_busy);
}

MappingClient::MappingClient(dds::Node& node, const ServiceTimeouts& timeouts)
    : timeouts_(timeouts),
      map_reader_(node, dds::topics::gaussian_map(), [this](const msg::GaussianMap& m) { maps_.add(m); }),
      fisher_reader_(node, dds::topics::fisher_diagonal(), [this](const msg::FisherDiagonal& f) { maps_.add(f); }),
      mapping_progress_(node, dds::topics::mapping_progress(), nullptr, 4096),
      frame_status_(node, dds::topics::frame_status(), nullptr, 1024) {}

void MappingClient::scene_reset(const std::string& episode, double asked_s) {
  maps_.forget(episode);
  maps_not_before_s_[episode] = asked_s - 1.0;
}

Expected<msg_convert::MapVersion> MappingClient::wait_for_map(const std::string& episode,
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
    if (dds::shutdown_requested()) return interrupted_failure("mapping");
    found = maps_.wait_latest(episode, covers_views, dds::Millis(100));
    for (const auto& st : frame_status_.take_all()) {
      if (st.episode_id().to_string() != episode || st.accepted()) continue;
      if (std::find(view_ids.begin(), view_ids.end(), st.view_id()) == view_ids.end()) continue;
      return Failure::invalid_argument("mapping rejected view " + std::to_string(st.view_id()) + ": " + st.reason().to_string());
    }
    for (const auto& p : mapping_progress_.take_all()) {
      if (p.episode_id().to_string() != episode || !on_progress) continue;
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

InferenceClient::InferenceClient(dds::Node& node, const ServiceTimeouts& timeouts)
    : timeouts_(timeouts), client_(node, dds::topics::grasp_sample_request(), dds::topics::grasp_sample_reply()) {}

Expected<msg::GraspSet> InferenceClient::sample_grasps(const msg::GraspSampleRequest& request) {
  return call_service(client_, request, "inference", timeouts_.discovery_s, timeouts_.inference_s, timeouts_.wait_while_busy);
}

ViewSelectionClient::ViewSelectionClient(dds::Node& node, const ServiceTimeouts& timeouts)
    : timeouts_(timeouts), client_(node, dds::topics::view_select_request(), dds::topics::view_select_reply()) {}

Expected<msg::ViewSelectReply> ViewSelectionClient::select_view(const msg::ViewSelectRequest& request) {
  return call_service(client_, request, "view_selection", timeouts_.discovery_s, timeouts_.view_selection_s, timeouts_.wait_while_busy);
}

}  // namespace agdds::service_clients
