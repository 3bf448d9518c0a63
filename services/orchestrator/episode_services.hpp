#pragma once
// The orchestrator's side of every service it drives, one call per episode step: the DDS clients
// and readers, created once per orchestrator run (so nothing a service publishes for an episode is
// missed) and shared by the episodes it runs. Each call returns the reply or a Failure whose reason
// says which service and why (no reply within the timeout, an error reply, a rejected frame), so
// an episode can end with that reason and the next one can still run.
// Thread: one episode at a time calls these; maps, H_D and progress arrive on DDS listener threads.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "agdds/dds/io.hpp"
#include "agdds/dds/request_reply.hpp"
#include "agdds/expected/expected.hpp"
#include "agdds/msg_convert/map_versions.hpp"

namespace agdds::orchestrator {

/// Timeouts of the calls, in seconds.
struct ServiceTimeouts {
  double discovery_s = 30;      ///< for a service's request and reply topics to match
  double scene_reset_s = 300;   ///< settling a pile in Simbody
  double camera_move_s = 60;    ///< IK, path check and the simulated move
  double frame_s = 10;          ///< the RGB-D frame after a move
  double mapping_s = 600;       ///< the map of the captured views (training)
  double inference_s = 120;     ///< Langevin sampling (and the entropy gradient)
  double view_selection_s = 120;
  double grasp_execution_s = 300;
};

/// A captured view: the reply of the move and the frame rendered there.
struct CapturedView {
  msg::CameraMoveReply move;
  msg::RgbdFrame frame;
  double wall_s = 0;  ///< the request, the move and the frame
};

class EpisodeServices {
 public:
  EpisodeServices(dds::Node& node, const ServiceTimeouts& timeouts);

  const ServiceTimeouts& timeouts() const { return timeouts_; }

  /// Names of the services whose status arrived within `wait` and is not STOPPING.
  std::vector<std::string> running_services(dds::Millis wait);

  Expected<msg::SceneDescription> reset_scene(const msg::SceneResetRequest& request);
  /// Moves the camera with capture on and waits for its frame.
  Expected<CapturedView> capture(const std::string& episode, std::uint32_t view_id, const msg::Pose& world_T_camera);
  /// Waits for the map of `episode` that covers every id in `view_ids` (and its H_D, briefly),
  /// calling `on_progress` with mapping's progress lines; a FrameStatus rejecting one of those
  /// views ends the wait with its reason.
  Expected<msg_convert::MapVersion> wait_for_map(const std::string& episode, const std::vector<std::uint32_t>& view_ids,
                                                 const std::function<void(const std::string&)>& on_progress);
  Expected<msg::GraspSet> sample_grasps(const msg::GraspSampleRequest& request);
  Expected<msg::ViewSelectReply> select_view(const msg::ViewSelectRequest& request);
  Expected<msg::GraspOutcome> execute_grasp(const msg::GraspExecuteRequest& request);

  /// Published on the episode result topic; waits (up to 2 s) until every matched reader has it,
  /// so the last result is not lost when the orchestrator exits right after.
  void publish_result(const msg::EpisodeResult& result) {
    results_.write(result);
    results_.wait_for_acknowledgments(dds::Millis(2000));
  }
  dds::Node& node() { return node_; }

 private:
  template <class Req, class Rep>
  Expected<Rep> call(dds::Client<Req, Rep>& client, const Req& request, const std::string& service, double timeout_s);

  dds::Node& node_;
  ServiceTimeouts timeouts_;
  msg_convert::MapVersionStore maps_{8};
  std::map<std::string, double> maps_not_before_s_;  ///< per episode: maps stamped earlier are of an older scene
  dds::Reader<msg::ServiceStatus> status_;
  dds::Reader<msg::GaussianMap> map_reader_;
  dds::Reader<msg::FisherDiagonal> fisher_reader_;
  dds::Reader<msg::MappingProgress> mapping_progress_;
  dds::Reader<msg::FrameStatus> frame_status_;
  dds::Reader<msg::RgbdFrame> frames_;
  dds::Client<msg::SceneResetRequest, msg::SceneDescription> scene_;
  dds::Client<msg::CameraMoveRequest, msg::CameraMoveReply> camera_;
  dds::Client<msg::GraspSampleRequest, msg::GraspSet> grasps_;
  dds::Client<msg::ViewSelectRequest, msg::ViewSelectReply> views_;
  dds::Client<msg::GraspExecuteRequest, msg::GraspOutcome> execute_;
  dds::Writer<msg::EpisodeResult> results_;
};

}  // namespace agdds::orchestrator
