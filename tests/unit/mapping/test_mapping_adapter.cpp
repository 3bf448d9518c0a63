// mapping's DDS adapter in one process (no service process to start): which frames are accepted,
// and the reason each rejected one gets, through the service kit exactly as the service runs it.
// The contract test (tests/contract/mapping/test_mapping.cpp) trains real maps in a real process.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <spdlog/sinks/ostream_sink.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <sstream>
#include <thread>

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/geometry/se3.hpp"
#include "agdds/msg_convert/convert.hpp"
#include "agdds/dds/request_reply.hpp"
#include "agdds/testing/contract_harness.hpp"
#include "mapping_adapter.hpp"

namespace agdds::mapping {
namespace {

using dds::Millis;

// A 16 x 12 frame of a grey wall 0.5 m in front of the camera.
msg::RgbdFrame wall_frame(const std::string& episode, std::uint32_t view_id) {
  const camera::PinholeCamera cam = camera::PinholeCamera::from_horizontal_fov(16, 12, 1.0);
  msg::RgbdFrame m;
  m.episode_id(episode);
  m.view_id(view_id);
  m.intrinsics(msg_convert::to_msg(cam));
  m.camera_pose(msg_convert::to_msg(geometry::look_at({0.3, 0, 0.5}, {0.5, 0, 0})));
  m.rgb().assign(16 * 12 * 3, 128);
  m.depth_m().assign(16 * 12, 0.5f);
  m.target_mask().assign(16 * 12, 0);
  return m;
}

class MappingAdapterTest : public ::testing::Test {
 protected:
  static MappingServiceConfig config() {
    MappingServiceConfig c;
    c.session.min_views = 3;  // nothing trains in these tests
    c.session.trainer.thread_count = 1;
    return c;
  }
  dds::DdsOptions options() const {
    dds::DdsOptions o;
    o.domain_id = domain_.id();
    return o;
  }
  void SetUp() override {
    ASSERT_TRUE(frames_.wait_for_readers(1, Millis(5000)));
    ASSERT_TRUE(scenes_.wait_for_readers(1, Millis(5000)));
    ASSERT_TRUE(status_.wait_for_writers(1, Millis(5000)));
  }

  void describe_scene(const std::string& episode, std::uint64_t request_id) {
    msg::SceneDescription d;
    d.reply().client_id("mapping_adapter_test");
    d.reply().request_id(request_id);
    d.episode_id(episode);
    ASSERT_TRUE(scenes_.write(d));
  }
  static msg::RgbdFrame frame(const std::string& episode, std::uint32_t view_id) {
    return wall_frame(episode, view_id);
  }
  msg::FrameStatus send(const msg::RgbdFrame& f) {
    EXPECT_TRUE(frames_.write(f));
    auto st = status_.wait_for(
        [&](const msg::FrameStatus& s) { return s.view_id() == f.view_id() && s.episode_id().to_string() == f.episode_id().to_string(); },
        Millis(5000));
    EXPECT_TRUE(st.has_value()) << "no FrameStatus for view " << f.view_id();
    return st.value_or(msg::FrameStatus{});
  }

  testing::DomainLease domain_;  // a domain of its own: no other test's services on it
  dds::ServiceRuntime runtime_{"mapping", options(), 0, dds::Millis(1000), dds::Millis(0)};  // no duplicate check in-process
  MappingAdapter adapter_{runtime_, config()};
  dds::Node node_{"mapping_adapter_test", options()};
  dds::Writer<msg::SceneDescription> scenes_{node_, dds::topics::episode_scene()};
  dds::Writer<msg::RgbdFrame> frames_{node_, dds::topics::rgbd_frames()};
  dds::Reader<msg::FrameStatus> status_{node_, dds::topics::frame_status(), nullptr, 64};
};

TEST_F(MappingAdapterTest, GivenFramesThenEachIsAcceptedOrRejectedWithItsReason) {
  auto st = send(frame("ep1", 0));
  EXPECT_FALSE(st.accepted());
  EXPECT_EQ(st.reason(), "no scene yet: frames are accepted after arm_sim described a scene");

  describe_scene("ep1", 1);
  ASSERT_TRUE(dds::poll_until([&] { return runtime_.describe().find("\"episode_id\":\"ep1\"") != std::string::npos; },
                              Millis(5000)));
  st = send(frame("other", 1));
  EXPECT_FALSE(st.accepted());
  EXPECT_EQ(st.reason(), "unknown episode 'other' (current episode: 'ep1')");

  msg::RgbdFrame short_rgb = frame("ep1", 2);
  short_rgb.rgb().resize(10);
  st = send(short_rgb);
  EXPECT_FALSE(st.accepted());
  EXPECT_EQ(st.reason().to_string().rfind("rgb has 10 values", 0), 0u) << st.reason().to_string();

  EXPECT_TRUE(send(frame("ep1", 3)).accepted());
  st = send(frame("ep1", 3));
  EXPECT_FALSE(st.accepted());
  EXPECT_NE(st.reason().to_string().find("already received"), std::string::npos) << st.reason().to_string();

  const auto j = nlohmann::json::parse(runtime_.describe());
  EXPECT_EQ(j.at("service"), "mapping");
  EXPECT_EQ(j.at("accepted_views"), 1);
  EXPECT_EQ(j.at("settings").at("min_views"), 3);
}

// Across hosts the episode topic can match after the frames' topic: a frame whose scene comes a
// moment later is held and then accepted; one of an episode that is already over is refused at once.
TEST_F(MappingAdapterTest, GivenAFrameJustBeforeItsSceneThenItIsHeldAndAcceptedOnceTheSceneArrives) {
  describe_scene("ep1", 1);
  ASSERT_TRUE(dds::poll_until([&] { return runtime_.describe().find("\"episode_id\":\"ep1\"") != std::string::npos; },
                              Millis(5000)));
  ASSERT_TRUE(frames_.write(frame("ep2", 0)));
  std::this_thread::sleep_for(Millis(300));
  EXPECT_FALSE(status_.take(Millis(10))) << "the frame was answered before its scene came";
  describe_scene("ep2", 2);
  auto st = status_.wait_for([](const msg::FrameStatus& s) { return s.episode_id().to_string() == "ep2"; }, Millis(5000));
  ASSERT_TRUE(st);
  EXPECT_TRUE(st->accepted()) << st->reason().to_string();
  EXPECT_EQ(st->view_id(), 0u);

  const auto t0 = std::chrono::steady_clock::now();
  const auto stale = send(frame("ep1", 1));
  EXPECT_FALSE(stale.accepted());
  EXPECT_EQ(stale.reason(), "unknown episode 'ep1' (current episode: 'ep2')");
  EXPECT_LT(std::chrono::steady_clock::now() - t0, MappingAdapter::kHoldUnknownEpisode) << "a past episode is not held";
}

// The log line of a cancelled training run says why it was cancelled: a new scene (naming the new
// episode) or the service shutting down (it used to say "new scene or shutdown" for both).
TEST(MappingAdapterCancel, TheLogSaysWhetherANewSceneOrTheShutdownCancelledTheRun) {
  std::ostringstream log;
  auto sink = std::make_shared<spdlog::sinks::ostream_sink_mt>(log);
  spdlog::default_logger()->sinks().push_back(sink);
  testing::DomainLease domain;
  dds::DdsOptions o;
  o.domain_id = domain.id();
  MappingServiceConfig c;
  c.session.min_views = 2;
  c.session.steps_per_view = 100000000;  // runs until cancelled
  c.session.trainer.thread_count = 1;
  auto runtime = std::make_unique<dds::ServiceRuntime>("mapping", o, 0, dds::Millis(1000), dds::Millis(0));
  auto adapter = std::make_unique<MappingAdapter>(*runtime, c);
  std::thread service([&] { runtime->run(); });
  dds::Node node("mapping_adapter_cancel_test", o);
  dds::Writer<msg::SceneDescription> scenes(node, dds::topics::episode_scene());
  dds::Writer<msg::RgbdFrame> frames(node, dds::topics::rgbd_frames());
  dds::Reader<msg::MappingProgress> progress(node, dds::topics::mapping_progress(), nullptr, 4096);
  ASSERT_TRUE(scenes.wait_for_readers(1, Millis(5000)));
  ASSERT_TRUE(frames.wait_for_readers(1, Millis(5000)));
  ASSERT_TRUE(progress.wait_for_writers(1, Millis(5000)));
  auto log_has = [&](const std::string& text) {
    return dds::poll_until([&] { return log.str().find(text) != std::string::npos; }, Millis(10000));
  };
  auto start_training = [&](const std::string& episode, std::uint64_t request_id) {
    msg::SceneDescription d;
    d.reply().client_id("mapping_adapter_test");
    d.reply().request_id(request_id);
    d.episode_id(episode);
    ASSERT_TRUE(scenes.write(d));
    ASSERT_TRUE(log_has("new episode '" + episode + "'")) << log.str();
    for (std::uint32_t v : {0u, 1u}) {
      msg::RgbdFrame f = wall_frame(episode, v);
      ASSERT_TRUE(frames.write(f));
    }
    ASSERT_TRUE(progress.wait_for([&](const msg::MappingProgress& p) { return p.episode_id().to_string() == episode; },
                                  Millis(10000))
                    .has_value())
        << "training of " << episode << " did not start:\n" << log.str();
  };
  start_training("ep1", 1);
  start_training("ep2", 2);  // the new scene cancels ep1's run
  EXPECT_TRUE(log_has("training run of episode 'ep1' cancelled: a new scene (episode 'ep2') replaced it")) << log.str();

  dds::Client<msg::ServiceCommandRequest, msg::ServiceCommandReply> client(node, dds::topics::service_command_request(),
                                                                         dds::topics::service_command_reply());
  ASSERT_TRUE(client.wait_for_server(Millis(5000)));
  msg::ServiceCommandRequest req;
  req.service_name("mapping");
  req.command(msg::COMMAND_SHUTDOWN);
  (void)client.call(req, Millis(5000));
  service.join();
  EXPECT_TRUE(log_has("training run of episode 'ep2' cancelled: the service is shutting down")) << log.str();
  EXPECT_EQ(log.str().find("new scene or shutdown"), std::string::npos) << log.str();
  adapter.reset();
  runtime.reset();
  auto& sinks = spdlog::default_logger()->sinks();
  sinks.erase(std::remove(sinks.begin(), sinks.end(), sink), sinks.end());
}

}  // namespace
}  // namespace agdds::mapping
