#pragma once
// DDS adapter of arm_sim: scene reset, camera move and grasp execution requests in, replies and
// RGB-D frames out.
// All requests run one at a time on the runtime's executor; one arriving meanwhile gets BUSY.

#include <memory>

#include "agdds/dds/request_reply.hpp"
#include "agdds/dds/service_runtime.hpp"
#include "arm_world.hpp"

namespace agdds::arm_sim {

/// The RgbdFrame message for a rendered frame (target mask as 0/1, instance ids as rendered).
msg::RgbdFrame to_frame_msg(const RgbdFrame& frame, const camera::PinholeCamera& camera, const Pose& world_T_camera);

class ArmSimAdapter {
 public:
  ArmSimAdapter(dds::ServiceRuntime& runtime, WorldConfig config);
  ~ArmSimAdapter();

 private:
  std::optional<msg::SceneDescription> on_scene_reset(const msg::SceneResetRequest& req);
  std::optional<msg::CameraMoveReply> on_camera_move(const msg::CameraMoveRequest& req);
  std::optional<msg::GraspOutcome> on_grasp_execute(const msg::GraspExecuteRequest& req);

  dds::ServiceRuntime& runtime_;
  ArmWorld world_;
  std::string episode_id_;
  uint64_t frame_seq_ = 0;
  dds::Writer<msg::RgbdFrame> frames_;
  std::unique_ptr<dds::Server<msg::SceneResetRequest, msg::SceneDescription>> scene_server_;
  std::unique_ptr<dds::Server<msg::CameraMoveRequest, msg::CameraMoveReply>> camera_server_;
  std::unique_ptr<dds::Server<msg::GraspExecuteRequest, msg::GraspOutcome>> grasp_server_;
};

}  // namespace agdds::arm_sim
