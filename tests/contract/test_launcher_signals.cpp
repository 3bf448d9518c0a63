// Ctrl-C on the main job: SIGINT to agdds_launch while arm_sim settles a pile, and while mapping trains, stops
// every process within seconds (and SIGKILL of the launcher still stops its services); the orchestrator writes the interrupted episode's report (marked
// interrupted, with the phase) and the launcher exits 130; no Fast DDS shared-memory file created
// by the run is left in /dev/shm. Serial: the /dev/shm check must not see another test's
// segments come and go.
#include <gtest/gtest.h>

#include <signal.h>

#include <algorithm>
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
  const std::string spec = R"(
name: contract_signals
services:
  - name: arm_sim
    executable: arm_sim_service
    args: ["--width", "160", "--height", "120", "--scene-cache", "0", "--scene-cache-dir", "off"]
  - name: mapping
    executable: mapping_service
    args: )" + mapping_args + R"(
  - name: inference
    executable: inference_service
  - name: view_selection
    executable: view_selection_service
job:
  executable: orchestrator
  args: ["--out", "${RUN_DIR}/episode", "--method", "activegrasp"]
)";
  const std::set<std::string> shm_before = testing::shm_entries();
  std::vector<std::string> extra;
  std::istringstream words(job_args);
  for (std::string a; words >> a;) extra.push_back(a);
  const auto launcher_process = testing::start_launcher(AGDDS_BIN_AGDDS_LAUNCH, spec, dir, domain.id(), {}, extra);
  process::ChildProcess& launcher = *launcher_process;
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

// kill -9 of the launcher runs none of its stopping code: its services (each in a process group
// of its own, so a terminal's Ctrl-C reaches only the launcher) used to run on as orphans, holding
// the domain. Now the kernel sends each SIGTERM when the launcher dies, and they stop cleanly.
TEST(LauncherSignals, SigkillOfTheLauncherStopsItsServices) {
  testing::DomainLease domain;
  const std::string dir = testing::make_temp_dir("launch_sigkill");
  const auto launcher_process = testing::start_launcher(AGDDS_BIN_AGDDS_LAUNCH, R"(
name: contract_sigkill
services:
  - name: mapping
    executable: mapping_service
  - name: view_selection
    executable: view_selection_service
)", dir, domain.id());
  process::ChildProcess& launcher = *launcher_process;
  ASSERT_TRUE(testing::wait_for_log(launcher, "all services READY", Millis(60000))) << launcher.log_tail(5000);
  std::vector<int> pids;
  const std::string log = launcher.log_tail(5000);
  const std::regex ready("READY  pid ([0-9]+)");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), ready); it != std::sregex_iterator(); ++it)
    pids.push_back(std::stoi((*it)[1]));
  ASSERT_EQ(pids.size(), 2u) << log;
  for (int pid : pids) EXPECT_TRUE(process::process_running(pid)) << "service pid " << pid << " should run before the kill";
  launcher.signal(SIGKILL);
  launcher.wait(Millis(5000));
  const auto t0 = Clock::now();
  bool all_gone = false;
  while (!all_gone && Clock::now() - t0 < std::chrono::seconds(15)) {
    all_gone = std::none_of(pids.begin(), pids.end(), [](int pid) { return process::process_running(pid); });
    if (!all_gone) std::this_thread::sleep_for(Millis(50));
  }
  std::printf("[ figures  ] services gone %.1f s after SIGKILL of the launcher\n",
              std::chrono::duration<double>(Clock::now() - t0).count());
  EXPECT_TRUE(all_gone) << "a service outlived its SIGKILLed launcher";
  for (int pid : pids)
    if (process::process_running(pid)) ::kill(pid, SIGKILL);
}

}  // namespace
}  // namespace agdds
