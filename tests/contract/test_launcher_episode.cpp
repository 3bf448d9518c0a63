// The main job end to end, small: agdds_launch starts arm_sim_service and mapping_service as their
// own processes, waits for READY, runs the orchestrator as the job, stops the services; the episode
// report and pictures must say what happened. Also the launcher's failure paths.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "agdds/testing/contract_harness.hpp"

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
  const std::string spec = r.run_dir + "/spec.yaml";
  std::ofstream(spec) << spec_text;
  const std::string bin_dir = fs::path(AGDDS_BIN_ARM_SIM_SERVICE).parent_path().string();
  process::ChildProcess p({AGDDS_BIN_AGDDS_LAUNCH,
                           {spec, "--bin-dir", bin_dir, "--run-dir", r.run_dir, "--domain", std::to_string(domain)},
                           {},
                           r.run_dir + "/launch.log"});
  auto code = p.wait(Millis(240000));
  r.exit_code = code ? *code : p.stop();
  r.log = p.log_tail(20000);
  return r;
}

TEST(LauncherEpisode, RunsTheServiceAndTheJobThenReportsAndStopsCleanly) {
  testing::DomainLease domain;
  const auto r = launch(R"(
name: contract_episode
services:
  - name: arm_sim
    executable: arm_sim_service
    args: ["--width", "160", "--height", "120"]
  - name: mapping
    executable: mapping_service
    args: ["--steps-per-view", "100", "--downsample", "1"]
job:
  executable: orchestrator
  args: ["--scene", "packed", "--seed", "3", "--objects", "4", "--out", "${RUN_DIR}/episode"]
)",
                        domain.id());
  ASSERT_EQ(r.exit_code, 0) << r.log;
  EXPECT_NE(r.log.find("arm_sim          READY"), std::string::npos) << r.log;
  EXPECT_NE(r.log.find("| arm_sim |"), std::string::npos) << "summary table missing:\n" << r.log;
  EXPECT_TRUE(fs::exists(r.run_dir + "/logs/arm_sim.log"));

  std::ifstream in(r.run_dir + "/episode/report.json");
  ASSERT_TRUE(in) << r.log;
  const auto report = nlohmann::json::parse(in);
  EXPECT_EQ(report.at("scene").at("kind"), "packed");
  EXPECT_EQ(report.at("scene").at("objects").size(), 4u);
  ASSERT_EQ(report.at("views").size(), 2u);
  for (const auto& v : report.at("views")) {
    EXPECT_TRUE(v.at("reached").get<bool>()) << v.dump();
    EXPECT_GT(v.at("valid_depth_ratio").get<double>(), 0.5) << v.dump();
  }
  // The map of the two fixed views, with H_D, drawn next to the camera images.
  ASSERT_TRUE(report.contains("map")) << report.dump(2) << r.log;
  const auto& map = report.at("map");
  EXPECT_EQ(map.at("version"), 1);
  EXPECT_EQ(map.at("view_ids"), nlohmann::json::array({0, 1}));
  EXPECT_EQ(map.at("training_steps"), 100);
  EXPECT_GT(map.at("num_gaussians").get<int>(), 100);
  EXPECT_TRUE(map.at("h_d_received").get<bool>());
  EXPECT_GT(map.at("h_d_sum").get<double>(), 0.0);
  ASSERT_EQ(map.at("psnr_at_views_db").size(), 2u);
  for (const auto& p : map.at("psnr_at_views_db")) EXPECT_GT(p.get<double>(), 20.0) << map.dump();
  EXPECT_GT(fs::file_size(r.run_dir + "/episode/map.png"), 1000u);
  EXPECT_EQ(report.at("stopped_after"), "mapping");
  EXPECT_NE(report.at("not_run").get<std::string>().find("grasp sampling"), std::string::npos)
      << "the report must say which stages did not run";
  EXPECT_NE(r.log.find("mapping: map v1 step 100/100"), std::string::npos) << "progress lines missing:\n" << r.log;
  EXPECT_GT(fs::file_size(r.run_dir + "/episode/views.png"), 1000u);
  EXPECT_GT(fs::file_size(r.run_dir + "/episode/views/view_00_rgb.png"), 1000u);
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
