// arm_sim's DDS adapter in one process (no service process to start): request validation and the
// reply status of each refusal, through the service kit exactly as the service runs it. The
// contract test (tests/contract/test_arm_sim.cpp) checks the same service as a real process.
#include <gtest/gtest.h>

#include <cmath>
#include <future>
#include <nlohmann/json.hpp>

#include "agdds/geometry/se3.hpp"
#include "agdds/msg_convert/convert.hpp"
#include "agdds/testing/contract_harness.hpp"
#include "arm_sim_adapter.hpp"

namespace agdds::arm_sim {
namespace {

using dds::Millis;

class ArmSimAdapterTest : public ::testing::Test {
 protected:
  static WorldConfig config() {
    WorldConfig c;
    c.urdf_path = std::string(AGDDS_ARM_SIM_MODELS_DIR) + "/panda_like.urdf";
    c.camera = camera::PinholeCamera::from_horizontal_fov(64, 48, 1.5707963267948966);
    return c;
  }
  void SetUp() override {
    ASSERT_TRUE(scene_.wait_for_server(Millis(5000)));
    ASSERT_TRUE(camera_.wait_for_server(Millis(5000)));
    ASSERT_TRUE(grasp_.wait_for_server(Millis(5000)));
  }

  msg::SceneResetRequest reset_request(const std::string& episode, uint32_t n, int32_t target = -1,
                                       msg::SceneKind kind = msg::SCENE_SINGLE) {
    msg::SceneResetRequest r;
    r.episode_id(episode);
    r.kind(kind);
    r.seed(2);
    r.num_objects(n);
    r.target_object_id(target);
    return r;
  }
  msg::CameraMoveRequest move_request(const geometry::Pose& pose, const std::string& episode = "ep1") {
    msg::CameraMoveRequest r;
    r.episode_id(episode);
    r.view_id(1);
    r.target_camera_pose(msg_convert::to_msg(pose));
    r.capture(false);
    return r;
  }
  static std::string reason(const msg::ReplyHeader& h) { return h.reason().to_string(); }
  dds::DdsOptions options() const {
    dds::DdsOptions o;
    o.domain_id = domain_.id();
    return o;
  }

  testing::DomainLease domain_;  // a domain of its own: no other test's services on it
  dds::ServiceRuntime runtime_{"arm_sim", options(), 0, dds::Millis(1000), dds::Millis(0)};  // no duplicate check in-process
  ArmSimAdapter adapter_{runtime_, config()};
  dds::Node node_{"arm_sim_adapter_test", options()};
  dds::Client<msg::SceneResetRequest, msg::SceneDescription> scene_{node_, dds::topics::scene_reset_request(),
                                                                   dds::topics::scene_reset_reply()};
  dds::Client<msg::CameraMoveRequest, msg::CameraMoveReply> camera_{node_, dds::topics::camera_move_request(),
                                                                   dds::topics::camera_move_reply()};
  dds::Client<msg::GraspExecuteRequest, msg::GraspOutcome> grasp_{node_, dds::topics::grasp_execute_request(),
                                                                 dds::topics::grasp_execute_reply()};
};

TEST_F(ArmSimAdapterTest, GivenNoSceneThenMovesAndGraspsAreFailedPrecondition) {
  auto m = camera_.call(move_request(geometry::look_at({0.4, 0, 0.4}, {0.5, 0, 0})), Millis(5000));
  ASSERT_TRUE(m) << m.error;
  EXPECT_EQ(m.reply->reply().status(), msg::STATUS_FAILED_PRECONDITION);
  EXPECT_NE(reason(m.reply->reply()).find("no scene yet"), std::string::npos);
  msg::GraspExecuteRequest g;
  g.episode_id("ep1");
  auto r = grasp_.call(g, Millis(5000));
  ASSERT_TRUE(r) << r.error;
  EXPECT_EQ(r.reply->reply().status(), msg::STATUS_FAILED_PRECONDITION);
}

TEST_F(ArmSimAdapterTest, GivenBadSceneResetsThenEachGetsItsStatusAndReason) {
  auto empty_episode = scene_.call(reset_request("", 1), Millis(5000));
  ASSERT_TRUE(empty_episode) << empty_episode.error;
  EXPECT_EQ(empty_episode.reply->reply().status(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(reason(empty_episode.reply->reply()), "episode_id is empty");

  auto bad_kind = scene_.call(reset_request("ep1", 1, -1, static_cast<msg::SceneKind>(42)), Millis(5000));
  ASSERT_TRUE(bad_kind);
  EXPECT_EQ(bad_kind.reply->reply().status(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(reason(bad_kind.reply->reply()), "unknown scene kind 42");

  auto none = scene_.call(reset_request("ep1", 0, -1, msg::SCENE_PILE), Millis(5000));
  ASSERT_TRUE(none);
  EXPECT_EQ(none.reply->reply().status(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(reason(none.reply->reply()), "num_objects must be in 1..30, got 0");
}

TEST_F(ArmSimAdapterTest, GivenASceneThenBadMovesAndGraspsAreRefusedWithReasonsAndDescribeNamesTheEpisode) {
  auto made = scene_.call(reset_request("ep1", 1), Millis(60000));
  ASSERT_TRUE(made.ok()) << made.error << (made.reply ? reason(made.reply->reply()) : "");
  auto unknown_target = scene_.call(reset_request("ep2", 1, 99), Millis(60000));
  ASSERT_TRUE(unknown_target);
  EXPECT_EQ(unknown_target.reply->reply().status(), msg::STATUS_NOT_FOUND);
  EXPECT_NE(reason(unknown_target.reply->reply()).find("target_object_id 99"), std::string::npos);

  auto wrong_episode = camera_.call(move_request(geometry::look_at({0.4, 0, 0.4}, {0.5, 0, 0}), "ep2"), Millis(5000));
  ASSERT_TRUE(wrong_episode);
  EXPECT_EQ(wrong_episode.reply->reply().status(), msg::STATUS_NOT_FOUND);
  EXPECT_EQ(reason(wrong_episode.reply->reply()), "unknown episode 'ep2' (current: 'ep1')");

  msg::CameraMoveRequest nan = move_request(geometry::Pose::Identity());
  nan.target_camera_pose().orientation().w(NAN);
  auto nan_reply = camera_.call(nan, Millis(5000));
  ASSERT_TRUE(nan_reply);
  EXPECT_EQ(nan_reply.reply->reply().status(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(reason(nan_reply.reply->reply()).find("target_camera_"), std::string::npos);

  auto far = camera_.call(move_request(geometry::look_at({1.5, 0, 0.5}, {0.5, 0, 0})), Millis(5000));
  ASSERT_TRUE(far);
  EXPECT_EQ(far.reply->reply().status(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(reason(far.reply->reply()).find("outside the workspace"), std::string::npos);

  // Unreachable is a reply with its payload: not reached, and why.
  auto unreachable = camera_.call(
      move_request(geometry::look_at({0.95, 0.0, 0.1}, {0.95, 0.0, 0.0}, Eigen::Vector3d::UnitX())), Millis(30000));
  ASSERT_TRUE(unreachable);
  EXPECT_EQ(unreachable.reply->reply().status(), msg::STATUS_UNREACHABLE);
  EXPECT_FALSE(unreachable.reply->reached());
  EXPECT_EQ(reason(unreachable.reply->reply()).rfind("camera pose unreachable: ", 0), 0u);

  msg::GraspExecuteRequest g;
  g.episode_id("ep1");
  g.lift_height_m(0.5);
  auto high = grasp_.call(g, Millis(5000));
  ASSERT_TRUE(high);
  EXPECT_EQ(high.reply->reply().status(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_NE(reason(high.reply->reply()).find("lift_height_m"), std::string::npos);
  g.lift_height_m(0.0);
  g.candidates().resize(2);
  g.candidates()[0].pose(msg_convert::to_msg(geometry::Pose::Identity()));
  g.candidates()[1].pose(msg_convert::to_msg(geometry::Pose::Identity()));
  g.candidates()[1].width_m(-1);
  auto negative = grasp_.call(g, Millis(5000));
  ASSERT_TRUE(negative);
  EXPECT_EQ(negative.reply->reply().status(), msg::STATUS_INVALID_ARGUMENT);
  EXPECT_EQ(reason(negative.reply->reply()).rfind("candidate 1: width_m", 0), 0u);
  g.candidates().clear();
  auto empty = grasp_.call(g, Millis(5000));
  ASSERT_TRUE(empty.ok());
  EXPECT_EQ(empty.reply->outcome(), msg::GRASP_INVALID);
  EXPECT_EQ(empty.reply->details(), "the candidate list is empty");

  const auto j = nlohmann::json::parse(runtime_.describe());
  EXPECT_EQ(j.at("episode_id"), "ep1");
  EXPECT_EQ(j.at("service"), "arm_sim");
  EXPECT_TRUE(j.contains("pid")) << "the base fields stay";
  EXPECT_EQ(j.at("camera").at("width"), 64);
}

}  // namespace
}  // namespace agdds::arm_sim
