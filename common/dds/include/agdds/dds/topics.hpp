#pragma once
// The topic catalogue: for each topic its name (from idl/topics.idl), its type and its QoS class
// (the XML profiles "<class>.writer" / "<class>.reader" in deploy/profiles). Services name topics
// only through these constants.

#include "agdds/msg/bench.h"
#include "agdds/msg/benchPubSubTypes.h"
#include "agdds/msg/camera.h"
#include "agdds/msg/cameraPubSubTypes.h"
#include "agdds/msg/common.h"
#include "agdds/msg/commonPubSubTypes.h"
#include "agdds/msg/episode.h"
#include "agdds/msg/episodePubSubTypes.h"
#include "agdds/msg/grasp.h"
#include "agdds/msg/graspPubSubTypes.h"
#include "agdds/msg/map.h"
#include "agdds/msg/mapPubSubTypes.h"
#include "agdds/msg/scene.h"
#include "agdds/msg/scenePubSubTypes.h"
#include "agdds/msg/topics.h"
#include "agdds/msg/view.h"
#include "agdds/msg/viewPubSubTypes.h"

#include <string>
#include <vector>

namespace agdds::dds {

/// Maps a generated message type to its generated TopicDataType.
template <class T>
struct PubSubTypeOf;

#define AGDDS_PUBSUB_TYPE(T)          \
  template <>                         \
  struct PubSubTypeOf<msg::T> {       \
    using type = msg::T##PubSubType;  \
  };
AGDDS_PUBSUB_TYPE(ServiceStatus)
AGDDS_PUBSUB_TYPE(ServiceCommandRequest)
AGDDS_PUBSUB_TYPE(ServiceCommandReply)
AGDDS_PUBSUB_TYPE(SceneResetRequest)
AGDDS_PUBSUB_TYPE(SceneDescription)
AGDDS_PUBSUB_TYPE(CameraMoveRequest)
AGDDS_PUBSUB_TYPE(CameraMoveReply)
AGDDS_PUBSUB_TYPE(RgbdFrame)
AGDDS_PUBSUB_TYPE(GraspExecuteRequest)
AGDDS_PUBSUB_TYPE(GraspOutcome)
AGDDS_PUBSUB_TYPE(GaussianMap)
AGDDS_PUBSUB_TYPE(FisherDiagonal)
AGDDS_PUBSUB_TYPE(MappingProgress)
AGDDS_PUBSUB_TYPE(FrameStatus)
AGDDS_PUBSUB_TYPE(GraspSampleRequest)
AGDDS_PUBSUB_TYPE(GraspSet)
AGDDS_PUBSUB_TYPE(EntropyGradient)
AGDDS_PUBSUB_TYPE(ViewSelectRequest)
AGDDS_PUBSUB_TYPE(ViewSelectReply)
AGDDS_PUBSUB_TYPE(EpisodeCommand)
AGDDS_PUBSUB_TYPE(EpisodeProgress)
AGDDS_PUBSUB_TYPE(EpisodeResult)
AGDDS_PUBSUB_TYPE(BenchSample)
AGDDS_PUBSUB_TYPE(BenchEcho)
#undef AGDDS_PUBSUB_TYPE

/// A topic of type T with the QoS class `qos` ("request", "reply", "event", "state", "status", "large").
template <class T>
struct TopicSpec {
  std::string name;
  std::string qos;
};

/// Name, type name and QoS class of a topic, without its C++ type (tools, docs, recorder).
struct TopicInfo {
  std::string name;
  std::string type_name;
  std::string qos;
};

// Accessors rather than global objects: the names are namespace-scope std::strings generated per
// translation unit, so functions avoid any static-initialisation order question.
namespace topics {
// clang-format off
inline TopicSpec<msg::ServiceStatus> service_status() { return {TOPIC_SERVICE_STATUS, "status"}; }
inline TopicSpec<msg::ServiceCommandRequest> service_command_request() { return {TOPIC_SERVICE_COMMAND_REQUEST, "request"}; }
inline TopicSpec<msg::ServiceCommandReply> service_command_reply() { return {TOPIC_SERVICE_COMMAND_REPLY, "reply"}; }

inline TopicSpec<msg::SceneResetRequest> scene_reset_request() { return {TOPIC_SCENE_RESET_REQUEST, "request"}; }
inline TopicSpec<msg::SceneDescription> scene_reset_reply() { return {TOPIC_SCENE_RESET_REPLY, "reply"}; }
inline TopicSpec<msg::CameraMoveRequest> camera_move_request() { return {TOPIC_CAMERA_MOVE_REQUEST, "request"}; }
inline TopicSpec<msg::CameraMoveReply> camera_move_reply() { return {TOPIC_CAMERA_MOVE_REPLY, "reply"}; }
inline TopicSpec<msg::RgbdFrame> rgbd_frames() { return {TOPIC_RGBD_FRAMES, "large"}; }
inline TopicSpec<msg::GraspExecuteRequest> grasp_execute_request() { return {TOPIC_GRASP_EXECUTE_REQUEST, "request"}; }
inline TopicSpec<msg::GraspOutcome> grasp_execute_reply() { return {TOPIC_GRASP_EXECUTE_REPLY, "reply"}; }

inline TopicSpec<msg::GaussianMap> gaussian_map() { return {TOPIC_GAUSSIAN_MAP, "state"}; }
inline TopicSpec<msg::FisherDiagonal> fisher_diagonal() { return {TOPIC_FISHER_DIAGONAL, "state"}; }
inline TopicSpec<msg::MappingProgress> mapping_progress() { return {TOPIC_MAPPING_PROGRESS, "event"}; }
// One status answers each frame, so it is a reply: TRANSIENT_LOCAL, or a status written before the
// mapping writer matched the sender's reader would be lost (discovery is not symmetric in time).
inline TopicSpec<msg::FrameStatus> frame_status() { return {TOPIC_FRAME_STATUS, "reply"}; }

inline TopicSpec<msg::GraspSampleRequest> grasp_sample_request() { return {TOPIC_GRASP_SAMPLE_REQUEST, "request"}; }
inline TopicSpec<msg::GraspSet> grasp_sample_reply() { return {TOPIC_GRASP_SET, "reply"}; }
inline TopicSpec<msg::EntropyGradient> entropy_gradient() { return {TOPIC_ENTROPY_GRADIENT, "event"}; }

inline TopicSpec<msg::ViewSelectRequest> view_select_request() { return {TOPIC_VIEW_SELECT_REQUEST, "request"}; }
inline TopicSpec<msg::ViewSelectReply> view_select_reply() { return {TOPIC_VIEW_SELECT_REPLY, "reply"}; }

// The scene of the current episode, published by arm_sim after each reset; services learn of a new
// episode here (state QoS: one that starts late still gets the current one).
inline TopicSpec<msg::SceneDescription> episode_scene() { return {TOPIC_EPISODE_SCENE, "state"}; }
inline TopicSpec<msg::EpisodeCommand> episode_command() { return {TOPIC_EPISODE_COMMAND, "request"}; }
inline TopicSpec<msg::EpisodeProgress> episode_progress() { return {TOPIC_EPISODE_PROGRESS, "event"}; }
inline TopicSpec<msg::EpisodeResult> episode_result() { return {TOPIC_EPISODE_RESULT, "event"}; }

inline TopicSpec<msg::BenchSample> bench_ping() { return {TOPIC_BENCH_PING, "large"}; }
inline TopicSpec<msg::BenchEcho> bench_echo() { return {TOPIC_BENCH_ECHO, "event"}; }
// clang-format on

/// Every topic of the catalogue, for tools that work on all of them (recorder, docs, tests).
std::vector<TopicInfo> all();
}  // namespace topics

}  // namespace agdds::dds
