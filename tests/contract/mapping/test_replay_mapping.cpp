// Proof of use of the recording tools with the mapping service: a live episode (arm_sim_service
// and mapping_service as processes, the test driving scene reset and two camera moves) is
// recorded with agdds_record; agdds_play replays the recorded scene description and frames into
// a fresh mapping_service on another domain, which must publish bitwise the same map and H_D as
// the live one (training is deterministic for the same frames, settings and seed).
#include <gtest/gtest.h>

#include <signal.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "agdds/mcap/reader.hpp"
#include "agdds/msg_convert/convert.hpp"
#include "agdds/service_clients/service_clients.hpp"
#include "agdds/testing/contract_harness.hpp"
#include "agdds/views/candidate_views.hpp"

namespace agdds {
namespace {

using dds::Millis;

const std::vector<std::string> kMappingArgs = {"--steps-per-view", "100", "--threads", "2", "--seed", "5"};

service_clients::ServiceTimeouts timeouts() {
  service_clients::ServiceTimeouts t;
  t.discovery_s = 10;
  t.scene_reset_s = 120;
  t.camera_move_s = 30;
  t.mapping_s = 120;
  return t;
}

// Messages of `topic` in the recording `file` (0 when it cannot be read).
int messages_of(const std::string& file, const std::string& topic) {
  try {
    const mcap::Reader r(file);
    int id = -1, n = 0;
    for (const auto& [cid, ch] : r.channels())
      if (ch.topic == topic) id = cid;
    r.for_each_message([&](const mcap::Message& m) { n += m.channel_id == id; });
    return n;
  } catch (const std::exception&) {
    return 0;
  }
}

TEST(ReplayIntoMapping, AFreshMappingServiceFedTheRecordingPublishesTheLiveMap) {
  const std::string dir = testing::make_temp_dir("replay_mapping");
  const std::string file = dir + "/live.mcap";
  testing::DomainLease replay_domain;  // held from the start, so it differs from the live one
  msg_convert::MapVersion live;
  std::string recorder_log;
  int frames = 0;  // camera frames in the recording
  // The recorder logs "matched 1 writer" when its reader has matched; the writer side matches on
  // its own, and a frame written before it has is not delivered (volatile). In a fresh-clone CI
  // run on 2026-12-25 the recording held the scene but neither frame: said and the live part
  // tried once more; two recordings without the frames fail.
  for (int attempt = 0; attempt < 2; ++attempt) {
    if (attempt > 0) {
      std::printf("[ figures  ] attempt 0: THE RECORDING HOLDS %d OF 2 FRAMES, trying once more\n", frames);
      std::filesystem::remove(file);
    }
    testing::DomainLease domain;
    dds::DdsOptions o;
    o.domain_id = domain.id();
    dds::Node node("replay_live", o);
    dds::Reader<msg::ServiceStatus> status(node, dds::topics::service_status());
    service_clients::ArmSimClient arm_sim(node, timeouts());
    service_clients::MappingClient mapping_client(node, timeouts());
    testing::ServiceProcess arm(AGDDS_BIN_ARM_SIM_SERVICE, "arm_sim", domain.id(), {"--width", "160", "--height", "120"});
    testing::ServiceProcess mapping(AGDDS_BIN_MAPPING_SERVICE, "mapping", domain.id(), kMappingArgs);
    std::string why;
    ASSERT_TRUE(arm.wait_ready(status, Millis(30000), &why)) << why;
    ASSERT_TRUE(mapping.wait_ready(status, Millis(30000), &why)) << why;
    testing::ServiceProcess recorder(AGDDS_BIN_AGDDS_RECORD, "recorder", domain.id(),
                                     {"-o", file, "--include", "ag/arm_sim/*", "--include", "ag/mapping/*", "--include", "ag/episode/*"});
    ASSERT_TRUE(testing::wait_for_log(recorder.child(), "ag/arm_sim/rgbd matched 1 writer", Millis(20000))) << recorder.log_tail();
    ASSERT_TRUE(testing::wait_for_log(recorder.child(), "ag/episode/scene matched 1 writer", Millis(20000)))
        << recorder.log_tail();

    msg::SceneResetRequest reset;
    reset.episode_id("replay-ep");
    reset.kind(msg::SCENE_PACKED);
    reset.seed(3);
    reset.num_objects(4);
    reset.target_object_id(-1);
    auto d = arm_sim.reset_scene(reset);
    ASSERT_TRUE(d.ok()) << d.failure().reason;
    Eigen::Vector3d target(0.5, 0, 0);
    for (const auto& ob : d->objects())
      if (ob.object_id() == d->target_object_id()) target = msg_convert::to_eigen(ob.pose().position());
    const auto views = views::fixed_views(target, 0.40, 35 * M_PI / 180, {M_PI / 2, 3 * M_PI / 2});
    for (std::uint32_t v = 0; v < views.size(); ++v) {
      auto r = arm_sim.capture("replay-ep", v, msg_convert::to_msg(views[v]));
      ASSERT_TRUE(r.ok()) << r.failure().reason;
    }
    auto m = mapping_client.wait_for_map("replay-ep", {0, 1});
    ASSERT_TRUE(m.ok()) << m.failure().reason << "\n" << mapping.log_tail();
    live = std::move(*m);
    std::this_thread::sleep_for(Millis(500));  // the map reaches the recorder too
    recorder.child().signal(SIGINT);
    const auto rc = recorder.child().wait(Millis(15000));
    ASSERT_TRUE(rc.has_value() && *rc == 0) << recorder.log_tail();
    recorder_log = recorder.log_tail();
    frames = messages_of(file, "ag/arm_sim/rgbd");
    if (frames >= 2) break;
  }
  ASSERT_GE(frames, 2) << "twice the recording missed frames; recorder log:\n" << recorder_log;

  // Replay the episode's scene and the frames into a fresh mapping service elsewhere.
  dds::DdsOptions o;
  o.domain_id = replay_domain.id();
  dds::Node node("replay_fresh", o);
  dds::Reader<msg::ServiceStatus> status(node, dds::topics::service_status());
  service_clients::MappingClient mapping_client(node, timeouts());
  testing::ServiceProcess fresh(AGDDS_BIN_MAPPING_SERVICE, "mapping", replay_domain.id(), kMappingArgs);
  std::string why;
  ASSERT_TRUE(fresh.wait_ready(status, Millis(30000), &why)) << why;
  testing::ServiceProcess player(AGDDS_BIN_AGDDS_PLAY, "player", replay_domain.id(),
                                 {file, "--include", "ag/episode/scene", "--include", "ag/arm_sim/rgbd",
                                  "--wait-readers-s", "10", "--force"});
  auto replayed = mapping_client.wait_for_map("replay-ep", {0, 1});
  // The service's own lines (a flood of transport warnings can fill the plain tail).
  auto own_lines = [&] {
    std::string out, line;
    std::istringstream in(fresh.child().log_tail(1 << 20));
    while (std::getline(in, line))
      if (line.find("mapping: ") != std::string::npos) out += line + "\n";
    return out;
  };
  ASSERT_TRUE(replayed.ok()) << replayed.failure().reason << "\n" << own_lines() << player.log_tail();
  const auto prc = player.child().wait(Millis(15000));
  EXPECT_TRUE(prc.has_value() && *prc == 0) << player.log_tail();

  const msg::GaussianMap& a = live.map;
  const msg::GaussianMap& b = replayed->map;
  EXPECT_EQ(a.map_version(), 1u);
  EXPECT_EQ(b.map_version(), 1u);
  EXPECT_EQ(b.view_ids(), a.view_ids());
  EXPECT_EQ(b.training_steps(), a.training_steps());
  ASSERT_EQ(b.num_gaussians(), a.num_gaussians());
  EXPECT_GT(a.num_gaussians(), 100u);
  EXPECT_EQ(b.means(), a.means()) << "means differ: training is not reproducible from the recording";
  EXPECT_EQ(b.log_scales(), a.log_scales());
  EXPECT_EQ(b.opacity_logits(), a.opacity_logits());
  EXPECT_EQ(b.colors(), a.colors());
  EXPECT_EQ(b.target_logits(), a.target_logits());
  EXPECT_EQ(b.final_loss(), a.final_loss());
  EXPECT_EQ(replayed->fisher->h_means(), live.fisher->h_means());
}

}  // namespace
}  // namespace agdds
