// The launcher's process management on the main job:
//  - Ctrl-C: SIGINT to agdds_launch while arm_sim settles a pile, and while mapping trains, stops
//    every process within seconds; the orchestrator writes the interrupted episode's report
//    (marked interrupted, with the phase) and the launcher exits 130; no Fast DDS shared-memory
//    file created by the run is left in /dev/shm. Serial: the /dev/shm check must not see another
//    test's segments come and go.
//  - restart: on-failure: a killed service is restarted and the job goes on; past max_restarts
//    the launcher stops the job and exits non-zero with the summary.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include "agdds/testing/contract_harness.hpp"

namespace agdds {
namespace {

namespace fs = std::filesystem;
using dds::Millis;
using Clock = std::chrono::steady_clock;

struct Interrupted {
  int exit_code = -1;
  double stop_s = 0;  ///< from SIGINT to the launcher's exit
  std::string log;
  nlohmann::json report;
  std::vector<std::string> leftover_shm;
};

// Launches the four services and one episode (`job_args` added), waits for `when` in the
// launcher's output, then sends SIGINT to the launcher alone (as a terminal's Ctrl-C does: the
// services and the job run in process groups of their own).
Interrupted interrupt_when(const std::string& when, const std::string& mapping_args, const std::string& job_args) {
  Interrupted r;
  testing::DomainLease domain;
  const std::string dir = testing::make_temp_dir("launch_signals");
  std::ofstream(dir + "/spec.yaml") << R"(
name: contract_signals
services:
  - name: arm_sim
    executable: arm_sim_service
    args: ["--width", "160", "--height", "120", "--scene-cache", "0"]
  - name: mapping
    executable: mapping_service
    args: )" << mapping_args << R"(
  - name: inference
    executable: inference_service
  - name: view_selection
    executable: view_selection_service
job:
  executable: orchestrator
  args: ["--out", "${RUN_DIR}/episode", "--method", "activegrasp"]
)";
  const std::set<std::string> shm_before = testing::shm_entries();
  const std::string bin_dir = fs::path(AGDDS_BIN_ARM_SIM_SERVICE).parent_path().string();
  std::vector<std::string> args{dir + "/spec.yaml", "--bin-dir", bin_dir, "--run-dir", dir, "--domain",
                                std::to_string(domain.id()), "--"};
  std::istringstream extra(job_args);
  for (std::string a; extra >> a;) args.push_back(a);
  process::ChildProcess launcher({AGDDS_BIN_AGDDS_LAUNCH, args, {}, dir + "/launch.log"});
  if (!testing::wait_for_log(launcher, when, Millis(180000))) {
    r.log = launcher.log_tail(20000);
    return r;
  }
  std::this_thread::sleep_for(Millis(300));
  launcher.signal(SIGINT);
  const auto t0 = Clock::now();
  const auto code = launcher.wait(Millis(60000));
  r.stop_s = std::chrono::duration<double>(Clock::now() - t0).count();
  r.exit_code = code ? *code : launcher.stop();
  r.log = launcher.log_tail(20000);
  std::ifstream report(dir + "/episode/report.json");
  if (report) r.report = nlohmann::json::parse(report);
  r.leftover_shm = testing::new_entries(shm_before, testing::shm_entries());
  return r;
}

void expect_clean_interrupt(const Interrupted& r, const std::string& phase) {
  EXPECT_EQ(r.exit_code, 128 + SIGINT) << r.log;
  EXPECT_LT(r.stop_s, 15.0) << "every process stops within a few seconds of Ctrl-C\n" << r.log;
  std::printf("[ figures  ] SIGINT in the %s phase: the launcher exited %.1f s later (code %d)\n", phase.c_str(),
              r.stop_s, r.exit_code);
  EXPECT_NE(r.log.find("orchestrator: interrupted by SIGTERM"), std::string::npos)
      << "the launcher forwards the stop to the job, which says so\n" << r.log;
  // Each service stopped within the launcher's grace period, not killed: exit 0 in the summary.
  for (const char* service : {"arm_sim", "mapping", "inference", "view_selection"})
    EXPECT_TRUE(std::regex_search(r.log, std::regex(std::string("\\| ") + service + " \\| [0-9]+ \\| 0 \\|")))
        << service << " did not exit 0\n" << r.log;
  ASSERT_TRUE(r.report.is_object()) << "no report of the interrupted episode\n" << r.log;
  EXPECT_EQ(r.report.at("completed"), false);
  EXPECT_EQ(r.report.at("interrupted"), true) << r.report.dump(2);
  EXPECT_EQ(r.report.at("failure").at("phase"), phase) << r.report.dump(2);
  EXPECT_NE(r.report.at("failure").at("reason").get<std::string>().find("interrupted by"), std::string::npos)
      << r.report.dump(2);
  EXPECT_TRUE(r.leftover_shm.empty()) << r.leftover_shm.size() << " /dev/shm files of the run left, e.g. "
                                      << (r.leftover_shm.empty() ? "" : r.leftover_shm.front()) << "\n" << r.log;
}

TEST(LauncherSignals, CtrlCWhileAPileSettlesStopsEverythingAndReportsTheEpisodeInterrupted) {
  const Interrupted r = interrupt_when("(settling in Simbody)", R"(["--steps-per-view", "60"])",
                                       "--scene pile --seed 14 --objects 10");
  expect_clean_interrupt(r, "scene");
}

TEST(LauncherSignals, CtrlCWhileMappingTrainsStopsEverythingAndReportsTheEpisodeInterrupted) {
  const Interrupted r = interrupt_when("mapping: map v1 step 250/", R"(["--steps-per-view", "3000", "--downsample", "1"])",
                                       "--scene packed --seed 3 --objects 4");
  expect_clean_interrupt(r, "fixed");
}

int pid_in_log(const std::string& log, const std::string& service) {
  std::smatch m;
  const std::regex ready("\\[launch\\] " + service + " +(?:READY|restarted) +pid +([0-9]+)");
  int pid = -1;
  for (auto it = std::sregex_iterator(log.begin(), log.end(), ready); it != std::sregex_iterator(); ++it)
    pid = std::stoi((*it)[1]);  // the latest start
  return pid;
}

TEST(LauncherRestart, AKilledServiceIsRestartedAndTheJobGoesOnUntilItsRestartsAreUsedUp) {
  testing::DomainLease domain;
  const std::string dir = testing::make_temp_dir("launch_restart");
  std::ofstream(dir + "/spec.yaml") << R"(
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
)";
  const std::string bin_dir = fs::path(AGDDS_BIN_ARM_SIM_SERVICE).parent_path().string();
  process::ChildProcess launcher({AGDDS_BIN_AGDDS_LAUNCH,
                                  {dir + "/spec.yaml", "--bin-dir", bin_dir, "--run-dir", dir, "--domain", std::to_string(domain.id())},
                                  {},
                                  dir + "/launch.log"});
  // First kill: while the first episode's map trains.
  ASSERT_TRUE(testing::wait_for_log(launcher, "mapping: map v1 step", Millis(180000))) << launcher.log_tail(20000);
  const int first = pid_in_log(launcher.log_tail(100000), "inference");
  ASSERT_GT(first, 0) << launcher.log_tail(20000);
  ASSERT_EQ(::kill(first, SIGKILL), 0);
  ASSERT_TRUE(testing::wait_for_log(launcher, "restarting it (1 of 1)", Millis(30000))) << launcher.log_tail(20000);
  ASSERT_TRUE(testing::wait_for_log(launcher, "inference        READY again", Millis(60000))) << launcher.log_tail(20000);
  // The job went on: the second episode ends in an outcome with the restarted inference.
  ASSERT_TRUE(testing::wait_for_log(launcher, "== episode 3 of 3", Millis(240000))) << launcher.log_tail(20000);
  const int second = pid_in_log(launcher.log_tail(100000), "inference");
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
  if (!results[0].at("completed").get<bool>())  // the killed call fails naming the service
    EXPECT_NE(results[0].at("failure").at("reason").get<std::string>().find("inference"), std::string::npos) << results[0].dump();
}

}  // namespace
}  // namespace agdds
