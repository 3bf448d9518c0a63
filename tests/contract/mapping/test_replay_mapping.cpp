// Proof of use of the recording tools with the mapping service: a live episode (arm_sim_service
// and mapping_service as processes, the test driving scene reset and two camera moves) is
// recorded with agdds_record; agdds_play replays the recorded scene description and frames into
// a fresh mapping_service on another domain, which must publish bitwise the same map and H_D as
// the live one (training is deterministic for the same frames, settings and seed).
#include <gtest/gtest.h>

#include <signal.h>

#include <fstream>
#include <sstream>

#include "agdds/dds/request_reply.hpp"
#include "agdds/msg_convert/convert.hpp"
#include "agdds/testing/contract_harness.hpp"
#include "agdds/views/candidate_views.hpp"

namespace agdds {
namespace {

using dds::Millis;

const std::vector<std::string> kMappingArgs = {"--steps-per-view", "100", "--threads", "2", "--seed", "5"};

struct Maps {
  std::optional<msg::GaussianMap> map;
  std::optional<msg::FisherDiagonal> fisher;
};

Maps wait_maps(dds::Reader<msg::GaussianMap>& maps, dds::Reader<msg::FisherDiagonal>& fisher, const std::string& ep) {
  Maps out;
  out.map = maps.wait_for([&](const msg::GaussianMap& m) { return m.episode_id().to_string() == ep && m.map_version() == 1; },
                          Millis(120000));
  out.fisher = fisher.wait_for(
      [&](const msg::FisherDiagonal& f) { return f.episode_id().to_string() == ep && f.map_version() == 1; }, Millis(10000));
  return out;
}

TEST(ReplayIntoMapping, AFreshMappingServiceFedTheRecordingPublishesTheLiveMap) {
  const std::string dir = testing::make_temp_dir("replay_mapping");
  const std::string file = dir + "/live.mcap";
  testing::DomainLease replay_domain;  // held from the start, so it differs from the live one
  Maps live;
  {
    testing::DomainLease domain;
    dds::DdsOptions o;
    o.domain_id = domain.id();
    dds::Node node("replay_live", o);
    dds::Reader<msg::ServiceStatus> status(node, dds::topics::service_status());
    dds::Reader<msg::GaussianMap> maps(node, dds::topics::gaussian_map(), nullptr, 8);
    dds::Reader<msg::FisherDiagonal> fisher(node, dds::topics::fisher_diagonal(), nullptr, 8);
    dds::Client<msg::SceneResetRequest, msg::SceneDescription> scene(node, dds::topics::scene_reset_request(),
                                                                      dds::topics::scene_reset_reply());
    dds::Client<msg::CameraMoveRequest, msg::CameraMoveReply> camera(node, dds::topics::camera_move_request(),
                                                                      dds::topics::camera_move_reply());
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
    ASSERT_TRUE(scene.wait_for_server(Millis(10000)));
    ASSERT_TRUE(camera.wait_for_server(Millis(10000)));

    msg::SceneResetRequest reset;
    reset.episode_id("replay-ep");
    reset.kind(msg::SCENE_PACKED);
    reset.seed(3);
    reset.num_objects(4);
    reset.target_object_id(-1);
    auto d = scene.call(reset, Millis(120000));
    ASSERT_TRUE(d.ok()) << d.error;
    Eigen::Vector3d target(0.5, 0, 0);
    for (const auto& ob : d.reply->objects())
      if (ob.object_id() == d.reply->target_object_id()) target = msg_convert::to_eigen(ob.pose().position());
    const auto views = views::fixed_views(target, 0.40, 35 * M_PI / 180, {M_PI / 2, 3 * M_PI / 2});
    for (std::uint32_t v = 0; v < views.size(); ++v) {
      msg::CameraMoveRequest move;
      move.episode_id("replay-ep");
      move.view_id(v);
      move.target_camera_pose(msg_convert::to_msg(views[v]));
      move.capture(true);
      auto r = camera.call(move, Millis(30000));
      ASSERT_TRUE(r.ok()) << r.error << (r.reply ? r.reply->reply().reason().to_string() : "");
    }
    live = wait_maps(maps, fisher, "replay-ep");
    ASSERT_TRUE(live.map.has_value()) << mapping.log_tail();
    ASSERT_TRUE(live.fisher.has_value()) << mapping.log_tail();
    std::this_thread::sleep_for(Millis(500));  // the map reaches the recorder too
    recorder.child().signal(SIGINT);
    const auto rc = recorder.child().wait(Millis(15000));
    ASSERT_TRUE(rc.has_value() && *rc == 0) << recorder.log_tail();
  }

  // Replay the episode's scene and the frames into a fresh mapping service elsewhere.
  dds::DdsOptions o;
  o.domain_id = replay_domain.id();
  dds::Node node("replay_fresh", o);
  dds::Reader<msg::ServiceStatus> status(node, dds::topics::service_status());
  dds::Reader<msg::GaussianMap> maps(node, dds::topics::gaussian_map(), nullptr, 8);
  dds::Reader<msg::FisherDiagonal> fisher(node, dds::topics::fisher_diagonal(), nullptr, 8);
  testing::ServiceProcess fresh(AGDDS_BIN_MAPPING_SERVICE, "mapping", replay_domain.id(), kMappingArgs);
  std::string why;
  ASSERT_TRUE(fresh.wait_ready(status, Millis(30000), &why)) << why;
  testing::ServiceProcess player(AGDDS_BIN_AGDDS_PLAY, "player", replay_domain.id(),
                                 {file, "--include", "ag/episode/scene", "--include", "ag/arm_sim/rgbd",
                                  "--wait-readers-s", "10", "--force"});  // into the live fresh mapping service
  const Maps replayed = wait_maps(maps, fisher, "replay-ep");
  ASSERT_TRUE(replayed.map.has_value()) << fresh.log_tail() << player.log_tail();
  ASSERT_TRUE(replayed.fisher.has_value()) << fresh.log_tail();
  const auto prc = player.child().wait(Millis(15000));
  EXPECT_TRUE(prc.has_value() && *prc == 0) << player.log_tail();

  const msg::GaussianMap& a = *live.map;
  const msg::GaussianMap& b = *replayed.map;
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
  EXPECT_EQ(replayed.fisher->h_means(), live.fisher->h_means());
}

}  // namespace
}  // namespace agdds
