// Three "hosts" on one machine: network namespaces the test creates itself, joined by veth links to
// a bridge, with no multicast between them. A discovery server (fastdds-tools) runs on host A; each
// host's processes use the LAN profile made by deploy/lan/make-profile.sh for its own address.
// Host A runs arm_sim and the episode (agdds_launch, job orchestrator), host B mapping and
// inference, host C view_selection: a whole episode crosses the links. Nothing is sent outside the
// namespaces (the CI network guard watches the real interfaces). Needs root (ip netns); skipped
// with the reason otherwise. SecuredMultiHost runs the same split with DDS Security: each host holds
// only its own identities, signed by one CA, and discovery goes by peer list (no server).

#include <gtest/gtest.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <chrono>
#include <memory>
#include <vector>

#include "agdds/mcap/reader.hpp"
#include "agdds/testing/contract_harness.hpp"

namespace agdds {
namespace {

namespace fs = std::filesystem;
using dds::Millis;

std::string shell_output(const std::string& command) {
  std::string out;
  if (FILE* p = ::popen(command.c_str(), "r")) {
    char buf[512];
    while (std::fgets(buf, sizeof buf, p)) out += buf;
    ::pclose(p);
  }
  return out;
}

bool run(const std::string& command) { return std::system((command + " > /dev/null 2>&1").c_str()) == 0; }

// Namespaces <prefix>-a (bridge br0, 10.77.N.1), -b (10.77.N.2) and -c (10.77.N.3); removed on
// destruction, which also ends every process still inside.
class Hosts {
 public:
  Hosts() : prefix_("agdds" + std::to_string(::getpid())), subnet_("10.77." + std::to_string(20 + ::getpid() % 200)) {}
  ~Hosts() {
    for (const char* h : {"a", "b", "c"}) run("ip netns delete " + ns(h));
  }
  // Empty on success, otherwise what failed.
  std::string create() {
    for (const char* h : {"a", "b", "c"})
      if (!run("ip netns add " + ns(h)) || !run("ip -n " + ns(h) + " link set lo up")) return "ip netns add " + ns(h);
    const std::string a = "ip -n " + ns("a");
    if (!run(a + " link add br0 type bridge") || !run(a + " link set br0 up") ||
        !run(a + " addr add " + ip("a") + "/24 dev br0"))
      return "the bridge in " + ns("a");
    for (const char* h : {"b", "c"}) {
      const std::string v = std::string("v") + h;
      if (!run(a + " link add " + v + " type veth peer name eth0 netns " + ns(h)) ||
          !run(a + " link set " + v + " master br0 up") || !run("ip -n " + ns(h) + " link set eth0 up") ||
          !run("ip -n " + ns(h) + " addr add " + ip(h) + "/24 dev eth0"))
        return "the link to " + ns(h);
    }
    return "";
  }
  std::string ns(const std::string& h) const { return prefix_ + "-" + h; }
  std::string ip(const std::string& h) const { return subnet_ + (h == "a" ? ".1" : h == "b" ? ".2" : ".3"); }
  /// Bytes received + sent by host h's link (B and C: eth0; A: the bridge).
  long long link_bytes(const std::string& h) const {
    const std::string dev = h == "a" ? "br0" : "eth0";
    long long total = 0;
    for (const char* dir : {"rx_bytes", "tx_bytes"})
      total += std::atoll(shell_output("ip netns exec " + ns(h) + " cat /sys/class/net/" + dev + "/statistics/" + dir).c_str());
    return total;
  }

 private:
  std::string prefix_, subnet_;
};

process::ChildSpec in_host(const Hosts& hosts, const std::string& h, const std::string& executable,
                           std::vector<std::string> args, const std::string& profile, const std::string& log) {
  std::vector<std::string> all{"netns", "exec", hosts.ns(h), executable};
  all.insert(all.end(), args.begin(), args.end());
  return {"ip", all, {{"AGDDS_DDS_PROFILE", profile}}, log};
}

const char* kServicesB = R"(
name: lan_host_b
services:
  - name: mapping
    executable: mapping_service
    args: ["--steps-per-view", "60"]
  - name: inference
    executable: inference_service
    restart: on-failure
    max_restarts: 1
)";
const char* kServicesC = R"(
name: lan_host_c
services:
  - name: view_selection
    executable: view_selection_service
)";
const char* kEpisodeA = R"(
name: lan_host_a
services:
  - name: arm_sim
    executable: arm_sim_service
    args: ["--width", "160", "--height", "120"]
job:
  executable: orchestrator
  args: ["--scene", "packed", "--seed", "3", "--objects", "4", "--method", "activegrasp",
         "--candidates", "24", "--ig-grasps", "32", "--ig-steps", "10", "--ig-fit-steps", "5",
         "--exec-grasps", "64", "--exec-steps", "20", "--exec-fit-steps", "5", "--execute-top", "16",
         "--out", "${RUN_DIR}/episode", "--results", "${RUN_DIR}/episodes.jsonl"]
)";

// The three hosts, their profiles and the services of B and C, READY. Unsecured: discovery through a
// server on A. Secured: discovery by peer list (Fast DDS 2.9 cannot pass secured discovery through a
// server) and per host a folder of its own identities, made with the CA of the "trusted machine".
class ThreeHosts : public ::testing::Test {
 protected:
  void start(bool secured) {
    if (::geteuid() != 0) GTEST_SKIP() << "needs root to create network namespaces (ip netns)";
    if (const std::string failed = hosts_.create(); !failed.empty())
      GTEST_SKIP() << "cannot create the test's network namespaces here (" << failed << "); run as root with ip netns";
    dir_ = testing::make_temp_dir(secured ? "secured_multi_host" : "multi_host");
    const std::string discovery = secured ? "--peers " + hosts_.ip("a") + "," + hosts_.ip("b") + "," + hosts_.ip("c")
                                          : hosts_.ip("a") + ":11811";
    for (const char* h : {"a", "b", "c"}) {
      profile_[h] = dir_ + "/profile-" + h + ".xml";
      const std::string make = std::string(AGDDS_SOURCE_DIR) + "/deploy/lan/make-profile.sh " + discovery + " " + hosts_.ip(h);
      ASSERT_EQ(std::system((make + " > " + profile_[h]).c_str()), 0) << make;
    }
    if (secured) {
      const std::string script = std::string(AGDDS_SOURCE_DIR) + "/deploy/security/make-security.sh ";
      const std::string ca = dir_ + "/pki-ca";
      ASSERT_EQ(std::system((script + ca + " --identities viewer > " + dir_ + "/pki.log 2>&1").c_str()), 0)
          << testing::read_text(dir_ + "/pki.log");
      const std::map<std::string, std::string> identities{
          {"a", "arm_sim,orchestrator,tools"}, {"b", "mapping,inference,tools"}, {"c", "view_selection,tools"}};
      for (const auto& [h, ids] : identities) {
        // As docs/deploy.md: made on the trusted machine for the path it will have on the host,
        // then copied there.
        pki_[h] = dir_ + "/pki-" + h;
        const std::string made = dir_ + "/made-" + h;
        const std::string make = script + made + " --ca " + ca + " --identities " + ids + " --base-profile " + profile_[h] +
                                 " --install-dir " + pki_[h];
        ASSERT_EQ(std::system((make + " >> " + dir_ + "/pki.log 2>&1").c_str()), 0) << make << "\n" << testing::read_text(dir_ + "/pki.log");
        ASSERT_FALSE(fs::exists(made + "/ca.key")) << "a host's folder never holds the CA key";
        ASSERT_TRUE(run("cp -a " + made + " " + pki_[h] + " && rm -r " + made));
      }
    }
    std::ofstream(dir_ + "/b.yaml") << kServicesB;
    std::ofstream(dir_ + "/c.yaml") << kServicesC;
    std::ofstream(dir_ + "/a.yaml") << kEpisodeA;
    bytes_b0_ = hosts_.link_bytes("b");
    bytes_c0_ = hosts_.link_bytes("c");
    if (!secured) start_discovery_server();
    host_b_ = launch("b", dir_ + "/b.yaml");
    host_c_ = launch("c", dir_ + "/c.yaml");
    ASSERT_TRUE(testing::wait_for_log(*host_b_, "inference        READY", Millis(60000))) << host_b_->log_tail();
    ASSERT_TRUE(testing::wait_for_log(*host_c_, "view_selection   READY", Millis(60000))) << host_c_->log_tail();
  }
  void TearDown() override {
    for (auto* launcher : {host_b_.get(), host_c_.get()})
      if (launcher) {
        launcher->signal(SIGTERM);
        EXPECT_TRUE(launcher->wait(Millis(30000))) << launcher->log_tail();
      }
  }

  void start_discovery_server() {
    // -b: the server keeps its discovery database in a backup file (in its working folder) and a
    // restarted one resumes from it; without it, the clients that knew the old server (same GUID)
    // never announce their endpoints to the new one.
    const std::string server = "cd " + dir_ + " && exec fast-discovery-server -i 0 -l " + hosts_.ip("a") + " -p 11811 -b";
    discovery_ = std::make_unique<process::ChildProcess>(process::ChildSpec{
        "ip", {"netns", "exec", hosts_.ns("a"), "sh", "-c", server}, {}, dir_ + "/discovery-" + std::to_string(servers_started_++) + ".log"});
    ASSERT_TRUE(testing::wait_for_log(*discovery_, "Server is running", Millis(10000))) << discovery_->log_tail();
  }
  std::unique_ptr<process::ChildProcess> launch(const std::string& h, const std::string& spec,
                                                std::vector<std::string> job_args = {}) {
    const std::string bin_dir = fs::path(AGDDS_BIN_AGDDS_LAUNCH).parent_path().string();
    std::vector<std::string> args{spec, "--bin-dir", bin_dir, "--run-dir", dir_ + "/run-" + h, "--domain", std::to_string(domain_.id())};
    if (pki_.count(h)) args.insert(args.end(), {"--security-dir", pki_.at(h)});
    if (!job_args.empty()) {
      args.push_back("--");
      args.insert(args.end(), job_args.begin(), job_args.end());
    }
    return std::make_unique<process::ChildProcess>(in_host(hosts_, h, AGDDS_BIN_AGDDS_LAUNCH, args, profile_[h],
                                                           dir_ + "/launch-" + h + ".log"));
  }
  // agdds_status on host A hears the services of hosts B and C (secured: with A's tools identity,
  // listening longer for the handshakes).
  void expect_status_on_a_lists_b_and_c() {
    std::vector<std::string> args{"--domain", std::to_string(domain_.id())};
    if (pki_.count("a")) args.insert(args.end(), {"--listen-s", "6", "--dds-profile", pki_.at("a") + "/tools/profile.xml"});
    process::ChildProcess status(in_host(hosts_, "a", AGDDS_BIN_AGDDS_STATUS, args, profile_["a"], dir_ + "/status.log"));
    ASSERT_TRUE(status.wait(Millis(30000)));
    const std::string table = status.log_tail();
    for (const char* service : {"| mapping |", "| inference |", "| view_selection |"})
      EXPECT_NE(table.find(service), std::string::npos) << service << " not heard from host A:\n" << table;
  }
  // Host A's launcher runs one episode: exit 0, the episode completed with its four views, the data
  // crossed both links, and no service logged a Fast DDS warning.
  void run_one_episode_on_a() {
    auto host_a = launch("a", dir_ + "/a.yaml");
    const auto code = host_a->wait(Millis(300000));
    ASSERT_TRUE(code) << "the episode did not end within 300 s\n" << host_a->log_tail();
    EXPECT_EQ(*code, 0) << host_a->log_tail(20000) << "\nhost B:\n" << host_b_->log_tail() << "\nhost C:\n" << host_c_->log_tail();
    const auto episodes = results();
    ASSERT_EQ(episodes.size(), 1u) << host_a->log_tail(20000);
    const auto& j = episodes[0];
    EXPECT_TRUE(j.at("completed").get<bool>()) << j.dump();
    const std::string outcome = j.at("outcome");
    EXPECT_TRUE(outcome == "success" || outcome == "drop" || outcome == "fail") << j.dump();
    std::ifstream report_file(dir_ + "/run-a/episode/report.json");  // one episode: --out is its folder
    ASSERT_TRUE(report_file) << j.dump();
    const auto report = nlohmann::json::parse(report_file);
    EXPECT_EQ(report.at("views").size(), 4u) << "2 fixed views and 2 chosen by view_selection on host C";

    // The frames (A -> B, C), the maps (B -> A, C) and the replies crossed the links.
    const double mb_b = (hosts_.link_bytes("b") - bytes_b0_) / 1e6, mb_c = (hosts_.link_bytes("c") - bytes_c0_) / 1e6;
    std::printf("[ figures  ] the episode moved %.1f MB over host B's link and %.1f MB over host C's%s\n", mb_b, mb_c,
                pki_.empty() ? "" : " (secured)");
    EXPECT_GT(mb_b, 1.0);
    EXPECT_GT(mb_c, 1.0);
    // Nothing alarming on any host: no Fast DDS warning in any service's log.
    for (const char* h : {"a", "b", "c"})
      for (const auto& entry : fs::directory_iterator(dir_ + "/run-" + h + "/logs")) {
        const std::string text = testing::read_text(entry.path().string());
        EXPECT_EQ(text.find("fastdds RTPS"), std::string::npos) << entry.path() << "\n" << text;
      }
  }
  std::vector<nlohmann::json> results() const {
    std::vector<nlohmann::json> out;
    std::ifstream in(dir_ + "/run-a/episodes.jsonl");
    for (std::string line; std::getline(in, line);) out.push_back(nlohmann::json::parse(line));
    return out;
  }

  Hosts hosts_;
  testing::DomainLease domain_;  // SHM is shared between namespaces: keep the domain apart from other tests
  std::string dir_;
  std::map<std::string, std::string> profile_;  // each host's LAN profile (the base of its secured ones)
  std::map<std::string, std::string> pki_;      // secured: each host's folder of identities
  long long bytes_b0_ = 0, bytes_c0_ = 0;
  int servers_started_ = 0;
  std::unique_ptr<process::ChildProcess> discovery_, host_b_, host_c_;
};

class MultiHost : public ThreeHosts {
 protected:
  void SetUp() override { start(false); }
};
class SecuredMultiHost : public ThreeHosts {
 protected:
  void SetUp() override { start(true); }
};

TEST_F(MultiHost, AnEpisodeRunsWithItsServicesOnThreeHostsThroughADiscoveryServer) {
  expect_status_on_a_lists_b_and_c();  // through the server
  run_one_episode_on_a();
}

// DDS Security across the hosts: each host holds only its own identities (never the CA key) and its
// profiles are made from its LAN profile. agdds_status on A, with the tools identity, lists the
// services of B and C; an episode completes; a participant without a certificate on host C (its LAN
// profile, no security) records nothing of it, though it does hear an unsecured responder on A.
TEST_F(SecuredMultiHost, ASecuredEpisodeRunsAcrossThreeHostsAndAParticipantWithoutACertificateOnTheLanHearsNothing) {
  const std::string domain = std::to_string(domain_.id());
  const std::string recording = dir_ + "/outsider.mcap";
  process::ChildProcess outsider(in_host(hosts_, "c", AGDDS_BIN_AGDDS_RECORD,
                                         {"--domain", domain, "-o", recording, "--include", "ag/arm_sim/rgbd", "--include",
                                          "ag/mapping/map", "--include", "ag/service/status"},
                                         profile_["c"], dir_ + "/outsider.log"));
  ASSERT_TRUE(testing::wait_for_log(outsider, "recorder: recording", Millis(30000))) << outsider.log_tail();

  expect_status_on_a_lists_b_and_c();  // with the tools identity
  run_one_episode_on_a();
  EXPECT_EQ(outsider.log_tail(100000).find("matched"), std::string::npos)
      << "a secured writer matched the participant without a certificate:\n" << outsider.log_tail();

  // The outsider's ears work: an unsecured responder on host A is heard on host C.
  process::ChildProcess plain(in_host(hosts_, "a", AGDDS_BIN_DDS_BENCH, {"--domain", domain, "echo"}, profile_["a"],
                                      dir_ + "/plain_echo.log"));
  EXPECT_TRUE(testing::wait_for_log(outsider, "ag/service/status matched 1", Millis(30000))) << outsider.log_tail();
  std::this_thread::sleep_for(std::chrono::seconds(2));  // a heartbeat or two of the plain responder
  plain.signal(SIGTERM);
  EXPECT_TRUE(plain.wait(Millis(15000)));
  outsider.signal(SIGINT);
  const auto rc = outsider.wait(Millis(15000));
  ASSERT_TRUE(rc && *rc == 0) << outsider.log_tail();
  const mcap::Reader r(recording);
  std::map<std::string, uint64_t> per_topic;
  r.for_each_message([&](const mcap::Message& m) { ++per_topic[r.channels().at(m.channel_id).topic]; });
  EXPECT_EQ(per_topic["ag/arm_sim/rgbd"], 0u) << "frames reached the participant without a certificate";
  EXPECT_EQ(per_topic["ag/mapping/map"], 0u) << "maps reached the participant without a certificate";
  EXPECT_GT(per_topic["ag/service/status"], 0u) << "the outsider hears no unsecured responder either: its silence proves nothing";
}

// Faults across hosts: the discovery server is killed and a new one started (it resumes from its
// backup file); then host C's link goes down for 10 s in the middle of an episode. The services
// find each other again, the episode hit by the outage ends (completed once the link is back: the
// LAN profile's 30 s lease keeps every match through it; or failed with the reason), the next one
// runs, and nothing hangs.
TEST_F(MultiHost, AfterTheServerRestartsAndALinkIsDownFor10SecondsTheNextEpisodeRuns) {
  discovery_->signal(SIGKILL);
  ASSERT_TRUE(discovery_->wait(Millis(5000)));
  start_discovery_server();

  const auto t0 = std::chrono::steady_clock::now();
  auto host_a = launch("a", dir_ + "/a.yaml", {"--episodes", "2", "--service-timeout-s", "60"});
  ASSERT_TRUE(testing::wait_for_log(*host_a, "waiting for the map of views [0,1]", Millis(120000))) << host_a->log_tail(20000);
  ASSERT_TRUE(run("ip -n " + hosts_.ns("c") + " link set eth0 down"));
  std::this_thread::sleep_for(std::chrono::seconds(10));
  ASSERT_TRUE(run("ip -n " + hosts_.ns("c") + " link set eth0 up"));
  const auto code = host_a->wait(Millis(300000));
  const double took_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(code) << "the episodes did not end within 300 s\n" << host_a->log_tail(20000);
  const auto episodes = results();
  ASSERT_EQ(episodes.size(), 2u) << host_a->log_tail(20000);
  const auto& hit = episodes[0];
  if (!hit.at("completed").get<bool>()) {
    const std::string reason = hit.at("failure").at("reason");
    EXPECT_FALSE(reason.empty()) << hit.dump();
  }
  EXPECT_TRUE(episodes[1].at("completed").get<bool>()) << "the episode after the outage runs: " << episodes[1].dump()
                                                        << "\n" << host_a->log_tail(20000);
  std::printf("[ figures  ] server restarted, host C's link down 10 s: episode 1 %s, episode 2 %s; %.1f s in all (exit %d)\n",
              hit.at("completed").get<bool>() ? "completed" : ("failed: " + hit.at("failure").at("reason").get<std::string>()).c_str(),
              episodes[1].at("completed").get<bool>() ? "completed" : "failed", took_s, *code);
}

// A service killed on another host: inference on host B dies (SIGKILL) while host A's first episode
// trains its map; B's launcher restarts it, the episode it hit ends (completed with the new
// instance, or failed naming inference), and the next one runs.
TEST_F(MultiHost, AServiceKilledOnAnotherHostIsRestartedThereAndTheNextEpisodeRuns) {
  auto host_a = launch("a", dir_ + "/a.yaml", {"--episodes", "2", "--service-timeout-s", "60"});
  ASSERT_TRUE(testing::wait_for_log(*host_a, "mapping: map v1 step", Millis(120000))) << host_a->log_tail(20000);
  const int killed = testing::launched_pid(host_b_->log_tail(100000), "inference");
  ASSERT_GT(killed, 0) << host_b_->log_tail();
  ASSERT_EQ(::kill(killed, SIGKILL), 0);
  ASSERT_TRUE(testing::wait_for_log(*host_b_, "inference        READY again", Millis(60000))) << host_b_->log_tail();
  const auto code = host_a->wait(Millis(300000));
  ASSERT_TRUE(code) << "the episodes did not end within 300 s\n" << host_a->log_tail(20000);
  const auto episodes = results();
  ASSERT_EQ(episodes.size(), 2u) << host_a->log_tail(20000);
  if (!episodes[0].at("completed").get<bool>()) {
    EXPECT_NE(episodes[0].at("failure").at("reason").get<std::string>().find("inference"), std::string::npos)
        << episodes[0].dump();
  }
  EXPECT_TRUE(episodes[1].at("completed").get<bool>()) << "the episode after the restart runs: " << episodes[1].dump();
  EXPECT_NE(testing::launched_pid(host_b_->log_tail(100000), "inference"), killed);
  std::printf("[ figures  ] inference killed on host B and restarted there: episode 1 %s, episode 2 %s\n",
              episodes[0].at("completed").get<bool>() ? "completed"
                                                      : ("failed: " + episodes[0].at("failure").at("reason").get<std::string>()).c_str(),
              episodes[1].at("completed").get<bool>() ? "completed" : "failed");
}

}  // namespace
}  // namespace agdds
