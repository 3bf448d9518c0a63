#pragma once
// DDS adapter of arm_sim: scene reset, camera move and grasp execution requests in, replies and
// RGB-D frames out; the scene of each new episode also on the episode topic (episode_scene). The service kit (ServiceRuntime::serve) runs the handlers one at a time on the
// request thread; one arriving meanwhile gets BUSY.

#include <mutex>
#include <string>

#include "agdds/dds/service_runtime.hpp"
#include "agdds/arm_sim/arm_world.hpp"

namespace agdds::arm_sim {

class ArmSimAdapter {
 public:
  ArmSimAdapter(dds::ServiceRuntime& runtime, WorldConfig config);

 private:
  // Request thread.
  Expected<msg::SceneDescription> on_scene_reset(const msg::SceneResetRequest& req);
  Expected<msg::CameraMoveReply> on_camera_move(const msg::CameraMoveRequest& req);
  Expected<msg::GraspOutcome> on_grasp_execute(const msg::GraspExecuteRequest& req);
  /// A scene exists and `episode_id` is its episode.
  Expected<void> check_episode(const std::string& episode_id) const;
  // DDS listener thread (DESCRIBE).
  nlohmann::json describe() const;

  ArmWorld world_;
  mutable std::mutex episode_mutex_;  ///< episode_id_ is read by DESCRIBE while a request runs
  std::string episode_id_;
  uint64_t frame_seq_ = 0;
  dds::Writer<msg::RgbdFrame> frames_;
  dds::Writer<msg::SceneDescription> episode_scene_;
};

}  // namespace agdds::arm_sim
