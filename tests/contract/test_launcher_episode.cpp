// The main job end to end, small: agdds_launch starts the services as their own processes, waits
// for READY, runs the orchestrator as the job (two short episodes), stops the services; each
// episode's report and pictures must say what happened. Also the launcher's failure paths.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "agdds/testing/contract_harness.hpp"
#include "short_episode_spec.hpp"

namespace agdds {
namespace {

namespace fs = std::filesystem;
using dds::Millis;

struct LaunchRun {
  int exit_code = -1;
  std::string log;
  std::string run_dir;
};

LaunchRun launch(const std::string& spec_text, int domain) {
  LaunchRun r;
  r.run_dir = testing::make_temp_dir("launch");
  const auto launcher = testing::start_launcher(AGDDS_BIN_AGDDS_LAUNCH, spec_text, r.run_dir, domain);
  process::ChildProcess& p = *launcher;
  auto code = p.wait(Millis(240000));
  r.exit_code = code ? *code : p.stop();
  r.log = p.log_tail(20000);
  return r;
}

TEST(LauncherEpisode, TwoShortEpisodesAcrossEveryServiceEndInAnOutcomeWithTheirReports) {
  testing::DomainLease domain;
  const auto r = launch(testing::short_episode_spec("contract_episode", 2), domain.id());
  ASSERT_EQ(r.exit_code, 0) << r.log;
  EXPECT_NE(r.log.find("arm_sim          READY"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("| inference |"), std::string::npos) << "summary table missing:\n" << r.log;
  EXPECT_TRUE(fs::exists(r.run_dir + "/logs/arm_sim.log"));
  EXPECT_NE(r.log.find("== episode 2 of 2"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("mapping: map v1 step 60/60"), std::string::npos) << "progress lines missing:\n" << r.log;
  // A normal run says nothing alarming: no Fast DDS warning (the SHM start-up one included, see
  // common/dds/src/node.cpp) and no ANSI colour codes in the terminal or any service's log.
  for (const auto& entry : fs::directory_iterator(r.run_dir + "/logs")) {
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(text.find("Buffer is being invalidated"), std::string::npos) << entry.path() << "\n" << text;
    EXPECT_EQ(text.find("fastdds RTPS"), std::string::npos) << entry.path() << "\n" << text;
    EXPECT_EQ(text.find("\x1b[3"), std::string::npos) << "colour codes in " << entry.path();
  }
  EXPECT_EQ(r.log.find("Buffer is being invalidated"), std::string::npos) << r.log;

  std::ifstream lines(r.run_dir + "/episodes.jsonl");
  int episodes = 0;
  for (std::string line; std::getline(lines, line); ++episodes) {
    const auto j = nlohmann::json::parse(line);
    SCOPED_TRACE(line);
    ASSERT_TRUE(j.at("completed").get<bool>());
    const std::string outcome = j.at("outcome");
    EXPECT_TRUE(outcome == "success" || outcome == "drop" || outcome == "fail" || outcome == "invalid");
    EXPECT_EQ(j.at("seed"), 3 + episodes);
    EXPECT_GT(j.at("times").at("mapping_s").get<double>(), 0.0);
    EXPECT_GT(j.at("times").at("inference_s").get<double>(), 0.0);

    const std::string dir = r.run_dir + "/episodes/" + j.at("episode_id").get<std::string>();
    std::ifstream in(dir + "/report.json");
    ASSERT_TRUE(in) << r.log;
    const auto report = nlohmann::json::parse(in);
    EXPECT_EQ(report.at("scene").at("kind"), "packed");
    EXPECT_EQ(report.at("scene").at("objects").size(), 4u);
    // 2 fixed views, then 2 chosen by activegrasp among the candidates, each followed by a map.
    ASSERT_EQ(report.at("views").size(), 4u);
    for (const auto& v : report.at("views")) {
      EXPECT_GT(v.at("valid_depth_ratio").get<double>(), 0.5) << v.dump();
    }
    EXPECT_EQ(report.at("views").at(2).at("kind"), "active");
    EXPECT_EQ(report.at("views").at(3).at("method"), "activegrasp");
    ASSERT_EQ(report.at("active_steps").size(), 2u);
    for (const auto& s : report.at("active_steps")) {
      EXPECT_EQ(s.at("candidates"), 24);
      EXPECT_GT(s.at("reachable").get<int>(), 0);
      EXPECT_GT(s.at("chosen_score").get<double>(), 0.0) << s.dump();
      EXPECT_GT(s.at("mean_entropy").get<double>(), 0.0) << s.dump();
    }
    ASSERT_EQ(report.at("maps").size(), 3u) << report.dump(2);
    const auto& map = report.at("maps").at(0);
    EXPECT_EQ(map.at("view_ids"), nlohmann::json::array({0, 1}));
    EXPECT_EQ(map.at("training_steps"), 60);
    EXPECT_GT(map.at("num_gaussians").get<int>(), 100);
    EXPECT_GT(map.at("h_d_sum").get<double>(), 0.0);
    for (const auto& p : map.at("psnr_at_views_db")) EXPECT_GT(p.get<double>(), 20.0) << map.dump();
    EXPECT_EQ(report.at("maps").at(2).at("view_ids"), nlohmann::json::array({0, 1, 2, 3}));
    EXPECT_EQ(report.at("execution").at("outcome"), outcome);
    // The line carries arm_sim's account of the execution, so committed lines tell why a grasp failed.
    EXPECT_FALSE(j.at("execution_details").get<std::string>().empty()) << line;
    EXPECT_EQ(j.at("execution_details"), report.at("execution").at("details"));
    EXPECT_EQ(report.at("grasps").at("sampled"), 64);
    EXPECT_GT(j.at("times").at("view_selection_s").get<double>(), 0.0);
    for (const char* pic : {"views.png", "map_v1.png", "map_v3.png", "candidates_step0.png", "candidates_step1.png",
                            "grasps.png", "views/view_03_rgb.png"})
      EXPECT_GT(fs::file_size(dir + "/" + pic), 1000u) << pic;
    EXPECT_NE(testing::read_text(dir + "/report.md").find("## Time per module"), std::string::npos);
  }
  EXPECT_EQ(episodes, 2);
}

TEST(LauncherEpisode, AMissingExecutableOrAServiceThatNeverGetsReadyFailsTheLaunch) {
  testing::DomainLease domain;
  const auto missing = launch("services:\n  - {name: ghost, executable: no_such_service}\n", domain.id());
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.log.find("no_such_service"), std::string::npos) << missing.log;

  const auto never = launch("services:\n  - {name: quitter, executable: /bin/true, ready_timeout_s: 3}\n", domain.id());
  EXPECT_EQ(never.exit_code, 1);
  EXPECT_NE(never.log.find("FAILED to become READY"), std::string::npos) << never.log;
}

}  // namespace
}  // namespace agdds
