#pragma once
// Typed clients of the services, one class per service, each call returning the reply or a
// Failure whose reason names the service and says why (not running, no reply within the timeout,
// an error reply with its status and reason, a rejected frame). The orchestrator drives episodes
// with them and the contract tests call the services through them, so both use one contract.
// Create a client once and keep it: its readers hear what the service publishes from then on.
// Thread: one caller at a time per client; replies, maps and frames arrive on DDS listener threads.

#include <cstdint>
#include <functional>
#include <algorithm>
#include <chrono>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "agdds/dds/io.hpp"
#include "agdds/dds/request_reply.hpp"
#include "agdds/dds/shutdown.hpp"
#include "agdds/expected/expected.hpp"
#include "agdds/msg_convert/map_versions.hpp"

namespace agdds::service_clients {

/// Timeouts of the calls, in seconds.
struct ServiceTimeouts {
  double discovery_s = 30;      ///< for a service's request and reply topics to match
  double scene_reset_s = 300;   ///< settling a pile in Simbody
  double camera_move_s = 60;    ///< IK, path check and the simulated move
  double frame_s = 10;          ///< the RGB-D frame after a move
  double mapping_s = 600;       ///< the map of the captured views (training)
  double inference_s = 120;     ///< Langevin sampling (and the entropy gradient)
  double view_selection_s = 120;
  /// Up to 64 plans and one arm trial; a pile trial can take minutes (seed 87's: 202 s under
  /// load, 4000 integrator steps of heavy mesh contact), so 300 s was too short beside other jobs.
  double grasp_execution_s = 900;
  /// A BUSY reply (the service still runs an earlier request, e.g. one this client gave up on) is
  /// sent again every 0.5 s until the call's own timeout, instead of failing at once. Off only
  /// where a test wants to see the refusal itself.
  bool wait_while_busy = true;
};

/// The Failure of a call cut short by SIGINT/SIGTERM (dds::shutdown_requested()): every wait of
/// these clients ends within about 100 ms of the signal, so the caller can report and exit.
Failure interrupted_failure(const std::string& service);
/// True when a Failure is interrupted_failure's.
bool is_interrupted(const Failure& failure);

/// One request and its reply: waits up to `discovery_s` for the server, then `timeout_s` for the
/// reply, either ended early by a shutdown signal. With `wait_while_busy`, a BUSY refusal is
/// retried every 0.5 s within the same `timeout_s`. An error reply becomes a Failure with the
/// reply's status and "<service> refused (<STATUS>): <reason>".
template <class Req, class Rep>
Expected<Rep> call_service(dds::Client<Req, Rep>& client, const Req& request, const std::string& service,
                           double discovery_s, double timeout_s, bool wait_while_busy = false) {
  using Clock = std::chrono::steady_clock;
  auto ms = [](double s) { return dds::Millis(static_cast<long long>(s * 1000)); };
  const std::function<bool()> stop = [] { return dds::shutdown_requested(); };
  if (!client.wait_for_server(ms(discovery_s), stop)) {
    if (stop()) return interrupted_failure(service);
    return Failure{msg::STATUS_INTERNAL, service + " is not running (no server matched within " +
                                             std::to_string(static_cast<int>(discovery_s)) + " s)"};
  }
  const auto start = Clock::now();
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  constexpr auto kBusyRetry = std::chrono::milliseconds(500);
  while (true) {
    const double left_s = std::chrono::duration<double>(deadline - Clock::now()).count();
    auto r = client.call(request, ms(std::max(0.0, left_s)), stop);
    if (r.stopped) return interrupted_failure(service);
    if (!r) return Failure{msg::STATUS_INTERNAL, service + ": " + r.error};
    if (r.ok()) return std::move(*r.reply);
    const msg::ReplyStatus status = r.reply->reply().status();
    if (status == msg::STATUS_BUSY && wait_while_busy && Clock::now() + kBusyRetry < deadline) {
      for (auto until = Clock::now() + kBusyRetry; Clock::now() < until;) {
        if (stop()) return interrupted_failure(service);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
      continue;
    }
    std::string why = service + " refused (" + dds::to_string(status) + "): " + r.reply->reply().reason().to_string();
    if (status == msg::STATUS_BUSY && wait_while_busy)
      why += " (still busy after " + std::to_string(static_cast<int>(timeout_s)) + " s of retries)";
    return Failure{status, why};
  }
}

/// A captured view: the reply of the move and the frame rendered there.
struct CapturedView {
  msg::CameraMoveReply move;
  msg::RgbdFrame frame;
  double wall_s = 0;  ///< the request, the move and the frame
};

/// arm_sim: scenes, camera moves (with their frames) and grasp execution.
class ArmSimClient {
 public:
  ArmSimClient(dds::Node& node, const ServiceTimeouts& timeouts);
  Expected<msg::SceneDescription> reset_scene(const msg::SceneResetRequest& request);
  /// The move alone; a reply with reached == false is a value (the reply says why).
  Expected<msg::CameraMoveReply> move_camera(const msg::CameraMoveRequest& request);
  /// Moves the camera with capture on and waits for its frame; not reached is a Failure.
  Expected<CapturedView> capture(const std::string& episode, std::uint32_t view_id, const msg::Pose& world_T_camera);
  Expected<msg::GraspOutcome> execute_grasp(const msg::GraspExecuteRequest& request);

 private:
  ServiceTimeouts timeouts_;
  dds::Reader<msg::RgbdFrame> frames_;
  dds::Client<msg::SceneResetRequest, msg::SceneDescription> scene_;
  dds::Client<msg::CameraMoveRequest, msg::CameraMoveReply> camera_;
  dds::Client<msg::GraspExecuteRequest, msg::GraspOutcome> execute_;
};

/// mapping: the map (and its H_D) that covers a set of views of an episode.
class MappingClient {
 public:
  MappingClient(dds::Node& node, const ServiceTimeouts& timeouts);
  /// The scene of `episode` was (re)set at `asked_s` (DDS clock): maps held under that id, and maps
  /// stamped before it (1 s slack for other hosts' clocks), are of an older scene from now on.
  void scene_reset(const std::string& episode, double asked_s);
  /// Waits for the latest map of `episode` that covers every id in `view_ids`, and its H_D,
  /// calling `on_progress` with mapping's progress lines (every 250 steps); a FrameStatus
  /// rejecting one of those views ends the wait with its reason.
  Expected<msg_convert::MapVersion> wait_for_map(const std::string& episode, const std::vector<std::uint32_t>& view_ids,
                                                 const std::function<void(const std::string&)>& on_progress = {});

 private:
  ServiceTimeouts timeouts_;
  msg_convert::MapVersionStore maps_{8};
  std::map<std::string, double> maps_not_before_s_;  ///< per episode: maps stamped earlier are of an older scene
  dds::Reader<msg::GaussianMap> map_reader_;
  dds::Reader<msg::FisherDiagonal> fisher_reader_;
  dds::Reader<msg::MappingProgress> mapping_progress_;
  dds::Reader<msg::FrameStatus> frame_status_;
};

/// inference: 512 Langevin grasps with p_S, and the entropy gradient when asked.
class InferenceClient {
 public:
  InferenceClient(dds::Node& node, const ServiceTimeouts& timeouts);
  Expected<msg::GraspSet> sample_grasps(const msg::GraspSampleRequest& request);

 private:
  ServiceTimeouts timeouts_;
  dds::Client<msg::GraspSampleRequest, msg::GraspSet> client_;
};

/// view_selection: the next view by a policy's score.
class ViewSelectionClient {
 public:
  ViewSelectionClient(dds::Node& node, const ServiceTimeouts& timeouts);
  Expected<msg::ViewSelectReply> select_view(const msg::ViewSelectRequest& request);

 private:
  ServiceTimeouts timeouts_;
  dds::Client<msg::ViewSelectRequest, msg::ViewSelectReply> client_;
};

}  // namespace agdds::service_clients
