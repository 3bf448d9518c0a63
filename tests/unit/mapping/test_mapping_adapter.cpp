// mapping's DDS adapter in one process (no service process to start): which frames are accepted,
// and the reason each rejected one gets, through the service kit exactly as the service runs it.
// The contract test (tests/contract/mapping/test_mapping.cpp) trains real maps in a real process.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "agdds/camera/pinhole_camera.hpp"
#include "agdds/geometry/se3.hpp"
#include "agdds/msg_convert/convert.hpp"
#include "agdds/testing/contract_harness.hpp"
#include "mapping_adapter.hpp"

namespace agdds::mapping {
namespace {

using dds::Millis;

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
  // A 16 x 12 frame of a grey wall 0.5 m in front of the camera.
  static msg::RgbdFrame frame(const std::string& episode, std::uint32_t view_id) {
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
  msg::FrameStatus send(const msg::RgbdFrame& f) {
    EXPECT_TRUE(frames_.write(f));
    auto st = status_.wait_for(
        [&](const msg::FrameStatus& s) { return s.view_id() == f.view_id() && s.episode_id().to_string() == f.episode_id().to_string(); },
        Millis(5000));
    EXPECT_TRUE(st.has_value()) << "no FrameStatus for view " << f.view_id();
    return st.value_or(msg::FrameStatus{});
  }

  testing::DomainLease domain_;  // a domain of its own: no other test's services on it
  dds::ServiceRuntime runtime_{"mapping", options()};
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

}  // namespace
}  // namespace agdds::mapping
