#pragma once
// The orchestrator's side of every service it drives, one call per episode step: the typed
// clients of common/service_clients (the same the contract tests use), created once per
// orchestrator run (so nothing a service publishes for an episode is missed) and shared by the
// episodes it runs, and the writer of the episode results. Each call returns the reply
// or a Failure whose reason says which service and why, so an episode can end with that reason
// and the next one can still run.
// Thread: one episode at a time calls these; maps, H_D and progress arrive on DDS listener threads.

#include <functional>
#include <string>
#include <vector>

#include "agdds/dds/io.hpp"
#include "agdds/service_clients/service_clients.hpp"

namespace agdds::orchestrator {

using service_clients::CapturedView;
using service_clients::ServiceTimeouts;

class EpisodeServices {
 public:
  EpisodeServices(dds::Node& node, const ServiceTimeouts& timeouts);

  const ServiceTimeouts& timeouts() const { return timeouts_; }

  /// Resets arm_sim's scene; maps held under the episode id, or stamped before the reset was
  /// asked for, are of an older scene from then on (an id given again with --episode-id).
  Expected<msg::SceneDescription> reset_scene(const msg::SceneResetRequest& request);
  Expected<CapturedView> capture(const std::string& episode, std::uint32_t view_id, const msg::Pose& world_T_camera) {
    return arm_sim_.capture(episode, view_id, world_T_camera);
  }
  Expected<msg_convert::MapVersion> wait_for_map(const std::string& episode, const std::vector<std::uint32_t>& view_ids,
                                                 const std::function<void(const std::string&)>& on_progress) {
    return mapping_.wait_for_map(episode, view_ids, on_progress);
  }
  Expected<msg::GraspSet> sample_grasps(const msg::GraspSampleRequest& request) { return inference_.sample_grasps(request); }
  Expected<msg::ViewSelectReply> select_view(const msg::ViewSelectRequest& request) { return views_.select_view(request); }
  Expected<msg::GraspOutcome> execute_grasp(const msg::GraspExecuteRequest& request) { return arm_sim_.execute_grasp(request); }

  /// Published on the episode result topic; waits (up to 2 s) until every matched reader has it,
  /// so the last result is not lost when the orchestrator exits right after.
  void publish_result(const msg::EpisodeResult& result) {
    results_.write(result);
    results_.wait_for_acknowledgments(dds::Millis(2000));
  }
  dds::Node& node() { return node_; }

 private:
  dds::Node& node_;
  ServiceTimeouts timeouts_;
  service_clients::ArmSimClient arm_sim_;
  service_clients::MappingClient mapping_;
  service_clients::InferenceClient inference_;
  service_clients::ViewSelectionClient views_;
  dds::Writer<msg::EpisodeResult> results_;
};

}  // namespace agdds::orchestrator
