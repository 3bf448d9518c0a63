// restart: on-failure in a launch spec: a service killed during the job is restarted (its READY
// announced), the job goes on and the episode after the restart ends in an outcome; killed again
// past max_restarts, the launcher stops the job and exits non-zero, the summary counting the
// restart.
#include <gtest/gtest.h>

#include <signal.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>

#include "agdds/testing/contract_harness.hpp"

namespace agdds {
namespace {

using dds::Millis;

TEST(LauncherRestart, AKilledServiceIsRestartedAndTheJobGoesOnUntilItsRestartsAreUsedUp) {
  testing::DomainLease domain;
  const std::string dir = testing::make_temp_dir("launch_restart");
  const auto launcher_process = testing::start_launcher(AGDDS_BIN_AGDDS_LAUNCH, R"(
name: contract_restart
services:
  - name: arm_sim
    executable: arm_sim_service
    args: ["--width", "160", "--height", "120"]
  - name: mapping
    executable: mapping_service
    args: ["--steps-per-view", "300", "--downsample", "1"]
  - name: inference
    executable: inference_service
    restart: on-failure
    max_restarts: 1
    restart_delay_s: 0.5
  - name: view_selection
    executable: view_selection_service
job:
  executable: orchestrator
  args: ["--scene", "packed", "--seed", "3", "--objects", "4", "--episodes", "3", "--method", "activegrasp",
         "--candidates", "24", "--ig-grasps", "32", "--ig-steps", "10", "--ig-fit-steps", "5",
         "--exec-grasps", "64", "--exec-steps", "20", "--exec-fit-steps", "5", "--execute-top", "16",
         "--out", "${RUN_DIR}/episodes", "--results", "${RUN_DIR}/episodes.jsonl"]
)", dir, domain.id());
  process::ChildProcess& launcher = *launcher_process;
  // First kill: while the first episode's map trains.
  ASSERT_TRUE(testing::wait_for_log(launcher, "mapping: map v1 step", Millis(180000))) << launcher.log_tail(20000);
  const int first = testing::launched_pid(launcher.log_tail(100000), "inference");
  ASSERT_GT(first, 0) << launcher.log_tail(20000);
  ASSERT_EQ(::kill(first, SIGKILL), 0);
  ASSERT_TRUE(testing::wait_for_log(launcher, "restarting it (1 of 1)", Millis(30000))) << launcher.log_tail(20000);
  ASSERT_TRUE(testing::wait_for_log(launcher, "inference        READY again", Millis(60000))) << launcher.log_tail(20000);
  // The job went on: the second episode ends in an outcome with the restarted inference.
  ASSERT_TRUE(testing::wait_for_log(launcher, "== episode 3 of 3", Millis(240000))) << launcher.log_tail(20000);
  const int second = testing::launched_pid(launcher.log_tail(100000), "inference");
  ASSERT_GT(second, 0);
  EXPECT_NE(second, first);
  // Second kill: no restart left, the launcher stops the job and says why.
  ASSERT_EQ(::kill(second, SIGKILL), 0);
  const auto code = launcher.wait(Millis(60000));
  const std::string log = launcher.log_tail(100000);
  ASSERT_TRUE(code.has_value()) << log;
  EXPECT_NE(*code, 0) << log;
  EXPECT_NE(log.find("1 restart(s) used of 1: stopping the job"), std::string::npos) << log;
  EXPECT_TRUE(std::regex_search(log, std::regex("\\| inference \\| [0-9]+ \\| -?[0-9]+ \\| 1 \\|"))) << "summary: 1 restart\n" << log;
  std::ifstream lines(dir + "/episodes.jsonl");
  std::vector<nlohmann::json> results;
  for (std::string line; std::getline(lines, line);) results.push_back(nlohmann::json::parse(line));
  ASSERT_GE(results.size(), 2u) << log;
  EXPECT_TRUE(results[1].at("completed").get<bool>()) << "the episode after the restart ran: " << results[1].dump();
  if (!results[0].at("completed").get<bool>()) {  // the killed call fails naming the service
    EXPECT_NE(results[0].at("failure").at("reason").get<std::string>().find("inference"), std::string::npos) << results[0].dump();
  }
}

}  // namespace
}  // namespace agdds
