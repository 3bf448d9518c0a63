#pragma once
// DDS adapter of the view selection service. In: the mapping service's GaussianMaps and
// FisherDiagonals (joined per episode by version, MapVersionStore), the inference service's
// EntropyGradients (per episode and version), arm_sim's RgbdFrames (the depth of the views taken,
// for the breyer method) and SceneDescriptions (the table height), and ViewSelectRequests. Out: one
// ViewSelectReply per request: every candidate (pose, reachable, score) and the best one.
//
// The orchestrator sends a request right after the inference service answered a grasp request with
// the entropy gradient, so the map, H_D or gradient of the requested version may still be on their
// way: the handler waits for them up to ViewSelectionServiceConfig::wait_s before refusing.
// Threads (dds/service_runtime.hpp): samples arrive on DDS listener threads and go into the stores
// (one mutex); requests run one at a time on the kit's request thread (one arriving meanwhile gets
// BUSY); DESCRIBE reads the stores and the last selection's figures under the same mutex.

#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/dds/service_runtime.hpp"
#include "agdds/msg/camera.h"
#include "agdds/msg/grasp.h"
#include "agdds/msg/scene.h"
#include "agdds/msg/view.h"
#include "agdds/msg_convert/map_versions.hpp"
#include "agdds/robot/camera_reach.hpp"
#include "agdds/splat/thread_pool.hpp"
#include "agdds/view_selection/view_selector.hpp"

namespace agdds::view_selection {

/// best.candidate_index of a reply that chose no view (the fixed method).
constexpr std::uint32_t kNoViewChosen = 0xFFFFFFFFu;

struct ViewSelectionServiceConfig {
  std::string urdf_path;          ///< the arm (arm_sim's panda_like.urdf); its camera link "camera_link"
  int threads = 2;                ///< threads scoring candidates (results do not depend on it)
  /// H_v's camera: mapping's training resolution (160 x 120 of arm_sim's 320 x 240, 90 degrees).
  int width = 160, height = 120;
  double hfov_rad = 1.5707963267948966;
  double wait_s = 10.0;           ///< how long a request waits for its map, H_D, gradient and views
  double max_reach_m = 1.0;       ///< arm_sim's workspace radius
  std::size_t maps_per_episode = 4;       ///< map versions (with H_D) kept per episode
  std::size_t episodes = 4;               ///< episodes whose maps and gradients are kept (the freshest)
  std::size_t gradients_per_episode = 4;  ///< entropy gradients kept per episode (newest versions)
  std::size_t max_depth_views = 16;       ///< depth views kept (of the newest episode only)
  std::uint32_t max_candidates = 4096;    ///< larger max_candidates are refused
};

class ViewSelectionAdapter {
 public:
  /// Throws (std::runtime_error, std::invalid_argument, std::out_of_range) when the URDF does not
  /// load or a setting is unusable; the reason names it.
  ViewSelectionAdapter(dds::ServiceRuntime& runtime, const ViewSelectionServiceConfig& config);

 private:
  Expected<msg::ViewSelectReply> on_select(const msg::ViewSelectRequest& req);
  nlohmann::json describe() const;
  void on_gradient(const msg::EntropyGradient& g);
  void on_frame(const msg::RgbdFrame& f);
  void on_scene(const msg::SceneDescription& s);

  const ViewSelectionServiceConfig config_;
  const camera::PinholeCamera camera_;
  /// One per thread (CameraReach is not thread-safe): the candidates' checks run in parallel on
  /// reach_pool_ before the selector scores them. Request thread only.
  std::vector<robot::CameraReach> reach_;
  std::unique_ptr<splat::ThreadPool> reach_pool_;
  ViewSelector selector_;      ///< request thread only
  msg_convert::MapVersionStore maps_;

  mutable std::mutex mutex_;   ///< guards everything below
  std::condition_variable cv_;
  std::map<std::string, std::map<std::uint64_t, msg::EntropyGradient>> gradients_;
  std::map<std::string, std::uint64_t> gradient_order_;  ///< episode -> arrival count of its latest gradient
  std::uint64_t gradient_count_ = 0;
  std::string views_episode_;  ///< the episode whose depth views are held
  std::map<std::uint32_t, DepthView> views_;  ///< by view_id
  std::map<std::string, double> table_z_;     ///< table top height per episode (SceneDescription)
  std::uint64_t selections_ = 0, refusals_ = 0;
  nlohmann::json last_selection_ = nullptr;
};

}  // namespace agdds::view_selection
