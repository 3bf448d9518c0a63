// A service dies in the middle of an episode: the orchestrator must end that episode as failed
// with a reason naming the service, and run the next episode once the service is back. Episodes
// run one after the other on the same services never take each other's maps. Every service is
// its own process; the test watches the episode topics like any other subscriber.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <nlohmann/json.hpp>

#include "agdds/testing/contract_harness.hpp"

namespace agdds {
namespace {

using dds::Millis;

TEST(EpisodeFaults, InferenceKilledMidEpisodeFailsThatEpisodeWithTheReasonAndTheNextOneRuns) {
  testing::DomainLease domain;
  const std::string dir = testing::make_temp_dir("episode_faults");
  dds::DdsOptions o;
  o.domain_id = domain.id();
  dds::Node node("episode_faults_test", o);
  dds::Reader<msg::ServiceStatus> status(node, dds::topics::service_status(), nullptr, 4096);
  dds::Reader<msg::EpisodeProgress> progress(node, dds::topics::episode_progress(), nullptr, 4096);
  dds::Reader<msg::EpisodeResult> results(node, dds::topics::episode_result(), nullptr, 64);

  testing::ServiceProcess arm(AGDDS_BIN_ARM_SIM_SERVICE, "arm_sim", domain.id(), {"--width", "160", "--height", "120"});
  testing::ServiceProcess mapping(AGDDS_BIN_MAPPING_SERVICE, "mapping", domain.id(),
                                  {"--steps-per-view", "800", "--downsample", "1"});  // seconds to kill in
  auto inference = std::make_unique<testing::ServiceProcess>(AGDDS_BIN_INFERENCE_SERVICE, "inference", domain.id());
  std::string why;
  for (auto* s : {&arm, &mapping, inference.get()}) ASSERT_TRUE(s->wait_ready(status, Millis(60000), &why)) << why;

  const std::string results_file = dir + "/episodes.jsonl";
  process::ChildProcess orchestrator(
      {AGDDS_BIN_ORCHESTRATOR,
       {"--domain", std::to_string(domain.id()), "--scene", "packed", "--seed", "3", "--objects", "4", "--episodes", "2",
        "--method", "fixed", "--exec-grasps", "64", "--exec-steps", "20", "--exec-fit-steps", "5", "--execute-top", "16",
        "--call-timeout-s", "8", "--service-timeout-s", "15", "--out", dir + "/out", "--results", results_file},
       {},
       dir + "/orchestrator.log"});

  // Kill inference while the first episode waits for its map (800 steps: several seconds); the
  // grasp request comes next and finds no inference: no reply, or no server once its lease ran out.
  auto p = progress.wait_for([](const msg::EpisodeProgress& m) { return m.phase() == msg::PHASE_MAPPING; }, Millis(120000));
  ASSERT_TRUE(p.has_value()) << orchestrator.log_tail();
  const std::string first = p->episode_id().to_string();
  inference->child().signal(SIGKILL);
  inference->stop();

  auto r1 = results.wait_for([&](const msg::EpisodeResult& r) { return r.episode_id().to_string() == first; }, Millis(120000));
  ASSERT_TRUE(r1.has_value()) << orchestrator.log_tail();
  EXPECT_FALSE(r1->completed());
  EXPECT_NE(r1->details().to_string().find("inference"), std::string::npos) << r1->details().to_string();
  EXPECT_EQ(r1->reply().status(), msg::STATUS_INTERNAL);

  // Back again: the second episode waits for it and completes.
  inference = std::make_unique<testing::ServiceProcess>(AGDDS_BIN_INFERENCE_SERVICE, "inference", domain.id());
  ASSERT_TRUE(inference->wait_ready(status, Millis(60000), &why)) << why;
  auto r2 = results.wait_for([&](const msg::EpisodeResult& r) { return r.episode_id().to_string() != first; }, Millis(180000));
  ASSERT_TRUE(r2.has_value()) << orchestrator.log_tail();
  EXPECT_TRUE(r2->completed()) << r2->details().to_string() << "\n" << orchestrator.log_tail();
  EXPECT_EQ(r2->seed(), 4u);
  EXPECT_EQ(r2->views_captured(), 2u);
  EXPECT_GT(r2->inference_time_s(), 0.0);

  const auto code = orchestrator.wait(Millis(30000));
  ASSERT_TRUE(code.has_value());
  EXPECT_EQ(*code, 1) << "one of the two episodes failed";
  // The results file says the same, one line per episode, and the failure's reason.
  std::ifstream in(results_file);
  std::vector<nlohmann::json> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(nlohmann::json::parse(l));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_FALSE(lines[0].at("completed").get<bool>());
  EXPECT_EQ(lines[0].at("failure").at("phase"), "execute");
  EXPECT_NE(lines[0].at("failure").at("reason").get<std::string>().find("inference"), std::string::npos);
  EXPECT_TRUE(lines[1].at("completed").get<bool>());
  // The shipped model's training-set hash names the weights that chose the grasp, in both.
  EXPECT_EQ(r2->grasp_model().to_string().rfind("fnv1a64:", 0), 0u) << r2->grasp_model().to_string();
  EXPECT_EQ(lines[1].at("grasp_model").get<std::string>(), r2->grasp_model().to_string());
  const std::string outcome = lines[1].at("outcome").get<std::string>();
  EXPECT_TRUE(outcome == "success" || outcome == "drop" || outcome == "fail" || outcome == "invalid") << outcome;
  EXPECT_NE(testing::read_text(dir + "/out/" + first + "/report.md").find("Not completed"), std::string::npos);
}

// Two orchestrator runs on the same running services, with the same --episode-id and different
// scenes: the second must wait for the map of its own views (mapping's last map, of the first
// scene, reaches its new reader too), so its map matches its own camera images.
TEST(EpisodeFaults, ARunWithAnEpisodeIdUsedBeforeNeverTakesTheOldScenesMap) {
  testing::DomainLease domain;
  const std::string dir = testing::make_temp_dir("episode_ids");
  dds::DdsOptions o;
  o.domain_id = domain.id();
  dds::Node node("episode_ids_test", o);
  dds::Reader<msg::ServiceStatus> status(node, dds::topics::service_status(), nullptr, 4096);
  testing::ServiceProcess arm(AGDDS_BIN_ARM_SIM_SERVICE, "arm_sim", domain.id(), {"--width", "160", "--height", "120"});
  testing::ServiceProcess mapping(AGDDS_BIN_MAPPING_SERVICE, "mapping", domain.id(),
                                  {"--steps-per-view", "100", "--downsample", "1", "--export-dir", dir + "/maps"});
  testing::ServiceProcess inference(AGDDS_BIN_INFERENCE_SERVICE, "inference", domain.id());
  std::string why;
  for (auto* s : {&arm, &mapping, &inference}) ASSERT_TRUE(s->wait_ready(status, Millis(60000), &why)) << why;
  auto run = [&](int seed) {
    const std::string out = dir + "/seed" + std::to_string(seed);
    process::ChildProcess orchestrator({AGDDS_BIN_ORCHESTRATOR,
                                        {"--domain", std::to_string(domain.id()), "--scene", "pile", "--objects", "6",
                                         "--seed", std::to_string(seed), "--episode-id", "same-id", "--method", "fixed",
                                         "--exec-grasps", "32", "--exec-steps", "10", "--exec-fit-steps", "5",
                                         "--execute-top", "8", "--out", out},
                                        {},
                                        out + ".log"});
    const auto code = orchestrator.wait(Millis(240000));
    EXPECT_TRUE(code.has_value()) << orchestrator.log_tail();
    std::ifstream in(out + "/report.json");
    return in ? nlohmann::json::parse(in) : nlohmann::json();
  };
  // Three episodes back to back on the same services, all with the same id.
  const std::vector<nlohmann::json> reports = {run(3), run(4), run(5)};
  std::set<std::string> hashes;
  for (std::size_t k = 0; k < reports.size(); ++k) {
    const nlohmann::json& r = reports[k];
    SCOPED_TRACE("episode " + std::to_string(k));
    ASSERT_TRUE(r.contains("maps")) << r.dump();
    ASSERT_EQ(r.at("maps").size(), 1u) << r.dump();
    hashes.insert(r.at("scene").at("hash").get<std::string>());
    // Each map was fitted to its own scene: it renders that episode's own views well.
    for (const auto& p : r.at("maps").at(0).at("psnr_at_views_db")) EXPECT_GT(p.get<double>(), 20.0) << r.dump(2);
    EXPECT_EQ(r.at("maps").at(0).at("training_steps"), 100);
  }
  EXPECT_EQ(hashes.size(), 3u) << "three different scenes";
  // Mapping started afresh on each scene (reset by the episode topic, not by the id).
  const std::string mapping_log = mapping.child().log_tail(1 << 20);
  for (const char* seed : {"scene seed 4", "scene seed 5"})
    EXPECT_NE(mapping_log.find(std::string("new episode 'same-id' (") + seed), std::string::npos) << mapping.log_tail();
  // The exports of the reused id are all kept, none overwritten.
  for (const char* f : {"/maps/same-id_map_v1.ply", "/maps/same-id_map_v1-2.ply", "/maps/same-id_map_v1-3.ply"})
    EXPECT_TRUE(std::filesystem::exists(dir + f)) << f << "\n" << mapping.log_tail();
}

}  // namespace
}  // namespace agdds
