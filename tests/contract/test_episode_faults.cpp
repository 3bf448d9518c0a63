// A service dies in the middle of an episode: the orchestrator must end that episode as failed
// with a reason naming the service, and run the next episode once the service is back. Every
// service is its own process; the test watches the episode topics like any other subscriber.
#include <gtest/gtest.h>
#include <signal.h>

#include <fstream>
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
  const std::string outcome = lines[1].at("outcome").get<std::string>();
  EXPECT_TRUE(outcome == "success" || outcome == "drop" || outcome == "fail" || outcome == "invalid") << outcome;
  EXPECT_NE(testing::read_text(dir + "/out/" + first + "/report.md").find("Not completed"), std::string::npos);
}

}  // namespace
}  // namespace agdds
