#pragma once
// DDS adapter of the mapping service. In: the episode topic (the scene arm_sim made at each reset
// opens an episode, dds/episode_tracker.hpp) and RGB-D frames. Out: a FrameStatus for every frame (accepted, or rejected with
// the reason), MappingProgress while training, and per training run a GaussianMap and its
// FisherDiagonal H_D with the same map_version.
//
// Threads (see the service kit, dds/service_runtime.hpp): DDS listener threads only check and
// convert frames (about a millisecond) and queue them; the kit's latest-input worker owns the
// MappingSession and trains. Frames arriving during a run are queued and trained on together in the
// next run. A new scene supersedes the running input: the run of the previous episode stops at its
// next progress point and that episode's map is dropped.

#include <atomic>
#include <chrono>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "agdds/dds/episode_tracker.hpp"
#include "agdds/dds/hold_queue.hpp"
#include "agdds/dds/io.hpp"
#include "agdds/dds/service_runtime.hpp"
#include "agdds/mapping/mapping_session.hpp"
#include "agdds/msg_convert/frame_convert.hpp"

namespace agdds::mapping {

struct MappingServiceConfig {
  MappingSettings session;
  msg_convert::FrameConversionSettings conversion;
  std::string export_dir;  ///< non-empty: a PNG (camera vs map per view) and a 3DGS .ply of every map version go here
};

class MappingAdapter {
 public:
  MappingAdapter(dds::ServiceRuntime& runtime, MappingServiceConfig config);

  /// A frame of an episode whose scene has not arrived yet is held this long before it is refused:
  /// across hosts the episode topic can match later than the frames' (discovery order is not
  /// guaranteed), and the scene then arrives a moment after the first frame.
  static constexpr std::chrono::milliseconds kHoldUnknownEpisode{1500};

 private:
  struct QueuedView {
    std::uint64_t episode_generation;
    std::uint32_t view_id;
    TrainingFrame frame;
  };
  /// The worker's input: "train the views queued for this episode". A newer episode supersedes it.
  struct TrainRequest {
    std::uint64_t episode_generation;
  };

  // DDS listener threads.
  void on_scene(const msg::SceneDescription& scene);
  void on_frame(const msg::RgbdFrame& frame);
  // Holds the frame when its episode is neither the current one nor a past one; true if held.
  bool hold_if_episode_unknown(const msg::RgbdFrame& frame);
  void refuse_held_frame(const msg::RgbdFrame& frame);  ///< held_'s timer thread: held too long
  nlohmann::json describe() const;  ///< settings, current episode, views, latest version
  // Any thread.
  void publish_frame_status(const std::string& episode_id, std::uint32_t view_id, const std::string& rejection);
  // Worker thread.
  void train(const TrainRequest& request, const std::atomic<bool>& cancelled);
  void publish_version(const MapVersion& v, const std::string& episode_id);
  void export_version(const MapVersion& v, const MappingSession& session);

  dds::ServiceRuntime& runtime_;
  const MappingServiceConfig config_;
  dds::Writer<msg::GaussianMap> map_writer_;
  dds::Writer<msg::FisherDiagonal> fisher_writer_;
  dds::Writer<msg::MappingProgress> progress_writer_;
  dds::Writer<msg::FrameStatus> status_writer_;

  mutable std::mutex mutex_;  // guards the fields down to latest_*
  std::string episode_id_;                 ///< "" until a scene was described
  std::uint64_t episode_generation_ = 0;   ///< +1 per scene; the worker compares it with its session's
  dds::EpisodeTracker episodes_;           ///< the episode topic: which scene reset is the current episode
  std::vector<std::uint32_t> accepted_views_;  ///< of the current episode, in arrival order
  int first_width_ = 0, first_height_ = 0; ///< training size of the episode's first view
  std::deque<QueuedView> queue_;
  /// Frames of episodes not announced yet (at most 8); taken and put under mutex_, so a scene
  /// arriving between the check and the hold still finds its frame.
  dds::HoldQueue<msg::RgbdFrame> held_;
  // Latest state for DESCRIBE (written by the worker).
  std::uint64_t latest_version_ = 0;
  int latest_gaussians_ = 0;
  int trained_views_ = 0;

  // Worker thread only.
  std::unique_ptr<MappingSession> session_;
  std::uint64_t session_generation_ = 0;
  std::string session_episode_;
  bool session_broken_ = false;  ///< a training run threw: the next run starts a fresh session

  dds::LatestInputWorker<TrainRequest>* worker_ = nullptr;  ///< owned by the runtime
};

}  // namespace agdds::mapping
