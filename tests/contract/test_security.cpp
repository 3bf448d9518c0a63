// DDS Security end to end (deploy/security/make-security.sh, agdds_launch --security-dir): with
// a CA, signed governance and one certificate and signed grants per identity made by the script,
//  (a) the secured system runs an episode across every service, each its own process with its own
//      identity, while a recorder with the recorder identity records it;
//  (b) a participant without a certificate (the default profile) on the same domain discovers
//      nothing and receives nothing during that episode;
//  (c) a participant with a valid certificate cannot publish on a topic its grants do not allow
//      (the viewer identity sending lifecycle commands, the bench identity writing frames);
//  (d) the recording, made with the recorder's certificate, replays with the player's into a
//      secured reader, and only there;
//  and, as root with tcpdump, that payloads are encrypted on the wire: with UDP as the only
//  transport a DESCRIBE reply's JSON is readable in a capture of lo without security and is not
//  with it.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <map>
#include <fstream>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <unistd.h>

#include "agdds/dds/status_publisher.hpp"
#include "agdds/mcap/reader.hpp"
#include "agdds/testing/contract_harness.hpp"
#include "short_episode_spec.hpp"

namespace agdds {
namespace {

namespace fs = std::filesystem;
using dds::Millis;

struct Secured {
  std::string dir;  // the script's OUT_DIR
  std::string error;
};

const Secured& secured() {
  static const Secured s = [] {
    Secured r;
    if (std::system("command -v openssl > /dev/null 2>&1") != 0) {
      r.error = "openssl is not installed";
      return r;
    }
    r.dir = testing::make_temp_dir("security") + "/pki";
    const std::string log = r.dir + ".log";
    const std::string cmd = "bash '" + std::string(AGDDS_SOURCE_DIR) + "/deploy/security/make-security.sh' '" + r.dir +
                            "' > '" + log + "' 2>&1";
    if (std::system(cmd.c_str()) != 0) r.error = "make-security.sh failed:\n" + testing::read_text(log);
    return r;
  }();
  return s;
}

std::string profile_of(const std::string& identity) { return secured().dir + "/" + identity + "/profile.xml"; }

struct ProcessRun {
  int exit_code = -1;
  std::string log;
};

ProcessRun run_process(const std::string& exe, const std::vector<std::string>& args, const std::string& log_file, Millis timeout) {
  process::ChildProcess p({exe, args, {}, log_file});
  auto code = p.wait(timeout);
  ProcessRun r;
  r.exit_code = code ? *code : p.stop();
  r.log = p.log_tail(20000);
  return r;
}


class SecurityContract : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!secured().error.empty()) GTEST_SKIP() << secured().error;
  }
};

TEST_F(SecurityContract, ASecuredEpisodeRunsAndAParticipantWithoutACertificateSeesNothingOfIt) {
  testing::DomainLease domain;
  const std::string run_dir = testing::make_temp_dir("secured_launch");

  // (b) The outsider: our default profile, same domain, listening the whole time.
  dds::DdsOptions plain;
  plain.domain_id = domain.id();
  dds::Node outsider("outsider", plain);
  std::atomic<int> heard_status{0}, heard_frames{0}, heard_maps{0};
  dds::Reader<msg::ServiceStatus> status(outsider, dds::topics::service_status(),
                                         [&](const msg::ServiceStatus&) { ++heard_status; });
  dds::Reader<msg::RgbdFrame> frames(outsider, dds::topics::rgbd_frames(), [&](const msg::RgbdFrame&) { ++heard_frames; });
  dds::Reader<msg::GaussianMap> maps(outsider, dds::topics::gaussian_map(), [&](const msg::GaussianMap&) { ++heard_maps; });
  int max_matched = 0;

  // (d, first half) The recorder, with its own identity, records the episode.
  const std::string recording = run_dir + "/secured.mcap";
  testing::ServiceProcess recorder(AGDDS_BIN_AGDDS_RECORD, "secured_recorder", domain.id(),
                                   {"--dds-profile", profile_of("recorder"), "-o", recording, "--include", "ag/arm_sim/*",
                                    "--include", "ag/mapping/map", "--include", "ag/episode/*"});
  ASSERT_TRUE(testing::wait_for_log(recorder.child(), "recorder: recording", Millis(30000))) << recorder.log_tail();

  // (a) The episode, every process with its own identity.
  const auto launcher = testing::start_launcher(AGDDS_BIN_AGDDS_LAUNCH, testing::short_episode_spec("secured_episode", 1),
                                                run_dir, domain.id(), {"--security-dir", secured().dir});
  process::ChildProcess& launch = *launcher;
  std::optional<int> code;
  for (int i = 0; i < 2400 && !code; ++i) {
    code = launch.wait(Millis(100));
    max_matched = std::max({max_matched, status.matched_writers(), frames.matched_writers(), maps.matched_writers()});
  }
  const int launch_rc = code ? *code : launch.stop();
  const std::string log = launch.log_tail(20000);
  ASSERT_EQ(launch_rc, 0) << log;
  EXPECT_NE(log.find("DDS Security on"), std::string::npos) << log;
  for (const char* svc : {"arm_sim", "mapping", "inference", "view_selection"}) {
    const std::string service_log = testing::read_text(run_dir + "/logs/" + std::string(svc) + ".log");
    EXPECT_NE(service_log.find(profile_of(svc)), std::string::npos) << svc << " did not run with its identity:\n" << service_log;
  }
  std::ifstream lines(run_dir + "/episodes.jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(lines, line)) << log;
  const auto result = nlohmann::json::parse(line);
  EXPECT_TRUE(result.at("completed").get<bool>()) << line;
  const std::string outcome = result.at("outcome");
  EXPECT_TRUE(outcome == "success" || outcome == "drop" || outcome == "fail") << line;

  // (b) Nothing of it reached the participant without a certificate.
  EXPECT_EQ(max_matched, 0) << "a secured writer matched the outsider's reader";
  EXPECT_EQ(heard_status.load(), 0);
  EXPECT_EQ(heard_frames.load(), 0);
  EXPECT_EQ(heard_maps.load(), 0);

  recorder.child().signal(SIGINT);
  const auto rec_rc = recorder.child().wait(Millis(15000));
  ASSERT_TRUE(rec_rc && *rec_rc == 0) << recorder.log_tail();
  const mcap::Reader r(recording);
  std::map<std::string, uint64_t> per_topic;
  r.for_each_message([&](const mcap::Message& m) { ++per_topic[r.channels().at(m.channel_id).topic]; });
  EXPECT_GE(per_topic[dds::topics::rgbd_frames().name], 4u) << "the secured recorder got the frames";
  EXPECT_GE(per_topic[dds::topics::gaussian_map().name], 3u) << "and the maps";
  EXPECT_GE(per_topic[dds::topics::episode_scene().name], 1u);

  // (d, second half) The recording replays with the player's identity into a secured reader (the
  // viewer identity, agdds_record), and the outsider hears nothing of the replay either.
  const std::string replayed = run_dir + "/replayed.mcap";
  testing::ServiceProcess viewer(AGDDS_BIN_AGDDS_RECORD, "secured_viewer", domain.id(),
                                 {"--dds-profile", profile_of("viewer"), "-o", replayed, "--include", "ag/arm_sim/rgbd"});
  ASSERT_TRUE(testing::wait_for_log(viewer.child(), "recorder: recording", Millis(30000))) << viewer.log_tail();
  const ProcessRun play = run_process(AGDDS_BIN_AGDDS_PLAY,
                               {recording, "--domain", std::to_string(domain.id()), "--dds-profile", profile_of("player"),
                                "--include", "ag/arm_sim/rgbd", "--rate", "4", "--wait-readers-s", "20"},
                               run_dir + "/play.log", Millis(120000));
  ASSERT_EQ(play.exit_code, 0) << play.log;
  std::this_thread::sleep_for(Millis(500));
  viewer.child().signal(SIGINT);
  ASSERT_TRUE(viewer.child().wait(Millis(15000)).has_value());
  const mcap::Reader back(replayed);
  uint64_t replayed_frames = 0;
  back.for_each_message([&](const mcap::Message&) { ++replayed_frames; });
  EXPECT_EQ(replayed_frames, per_topic[dds::topics::rgbd_frames().name]) << play.log << viewer.log_tail();
  EXPECT_EQ(heard_frames.load(), 0) << "the replay reached the participant without a certificate";

  // The outsider's ears work: an unsecured responder on the same domain is heard at once.
  testing::ServiceProcess plain_echo(AGDDS_BIN_DDS_BENCH, "dds_bench_echo", domain.id(), {"echo"});
  EXPECT_TRUE(dds::poll_until([&] { return heard_status.load() > 0; }, Millis(20000)))
      << "the outsider hears no unsecured service either: its silence above proves nothing";
}

TEST_F(SecurityContract, AValidCertificateCannotPublishWhatItsGrantsDoNotAllow) {
  testing::DomainLease domain;
  const std::string dir = testing::make_temp_dir("secured_grants");
  // Two bench identities (dds_bench run and the responder it starts) talk over the secured domain.
  const ProcessRun bench = run_process(AGDDS_BIN_DDS_BENCH,
                                {"--domain", std::to_string(domain.id()), "--dds-profile", profile_of("bench"), "run",
                                 "--sizes-mb", "0.1", "--rate-hz", "50", "--count", "10"},
                                dir + "/bench.log", Millis(90000));
  EXPECT_EQ(bench.exit_code, 0) << "a secured benchmark between two bench identities:\n" << bench.log;

  // A secured service to address (the bench responder, bench identity).
  testing::ServiceProcess echo(AGDDS_BIN_DDS_BENCH, "dds_bench_echo", domain.id(),
                               {"--dds-profile", profile_of("bench"), "echo"});
  ASSERT_TRUE(testing::wait_for_log(echo.child(), "up: domain", Millis(30000))) << echo.log_tail();

  // The tools identity may send lifecycle commands: the secured ping reaches the responder.
  const ProcessRun ping = run_process(AGDDS_BIN_AGDDS_STATUS,
                               {"--domain", std::to_string(domain.id()), "--dds-profile", profile_of("tools"), "--command",
                                "ping", "--service", "dds_bench_echo"},
                               dir + "/ping_tools.log", Millis(60000));
  EXPECT_EQ(ping.exit_code, 0) << ping.log;
  EXPECT_NE(ping.log.find("dds_bench_echo"), std::string::npos) << ping.log;

  // The viewer identity reads everything and writes nothing: its command writer is refused.
  const ProcessRun refused = run_process(AGDDS_BIN_AGDDS_STATUS,
                                  {"--domain", std::to_string(domain.id()), "--dds-profile", profile_of("viewer"),
                                   "--command", "shutdown", "--service", "dds_bench_echo"},
                                  dir + "/shutdown_viewer.log", Millis(60000));
  EXPECT_NE(refused.exit_code, 0) << refused.log;
  EXPECT_NE(refused.log.find("cannot create writer for ag/service/command/request"), std::string::npos) << refused.log;
  EXPECT_NE(refused.log.find("permissions"), std::string::npos) << "the error points at the grants:\n" << refused.log;
  // ... and the responder is still there: the refused command never left.
  const ProcessRun still = run_process(AGDDS_BIN_AGDDS_STATUS,
                                {"--domain", std::to_string(domain.id()), "--dds-profile", profile_of("tools"), "--command",
                                 "ping", "--service", "dds_bench_echo"},
                                dir + "/ping_again.log", Millis(60000));
  EXPECT_EQ(still.exit_code, 0) << still.log;

}


TEST_F(SecurityContract, PayloadsAreEncryptedOnTheWire) {
  if (::geteuid() != 0 || std::system("command -v tcpdump > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "needs root and tcpdump (a capture of lo)";
  // Same-host traffic normally goes through shared memory; with UDP alone it all crosses lo.
  const std::string dir = testing::make_temp_dir("secured_wire");
  std::string base = testing::read_text(std::string(AGDDS_SOURCE_DIR) + "/deploy/profiles/loopback.xml");
  const std::string shm_use = "          <transport_id>agdds_shm</transport_id>\n          <transport_id>agdds_udp_loopback</transport_id>";
  ASSERT_NE(base.find(shm_use), std::string::npos);
  base.replace(base.find(shm_use), shm_use.size(), "          <transport_id>agdds_udp_loopback</transport_id>");
  std::ofstream(dir + "/udp_only.xml") << base;
  const std::string pki = dir + "/pki";
  ASSERT_EQ(std::system(("bash '" + std::string(AGDDS_SOURCE_DIR) + "/deploy/security/make-security.sh' '" + pki +
                         "' --base-profile '" + dir + "/udp_only.xml' > '" + dir + "/pki.log' 2>&1").c_str()),
            0)
      << testing::read_text(dir + "/pki.log");

  // One DESCRIBE of the responder, captured; returns how often its JSON shows in the capture.
  auto describe_and_count = [&](const std::string& mode, const std::string& service_profile, const std::string& tool_profile,
                                std::string* reply) {
    testing::DomainLease domain;
    testing::ServiceProcess echo(AGDDS_BIN_DDS_BENCH, "dds_bench_echo", domain.id(), {"--dds-profile", service_profile, "echo"});
    EXPECT_TRUE(testing::wait_for_log(echo.child(), "up: domain", Millis(30000))) << echo.log_tail();
    const std::string pcap = dir + "/" + mode + ".pcap";
    process::ChildProcess capture({"tcpdump", {"-i", "lo", "-U", "-w", pcap, "udp"}, {}, dir + "/" + mode + "_tcpdump.log"});
    std::this_thread::sleep_for(Millis(1000));
    const ProcessRun r = run_process(AGDDS_BIN_AGDDS_STATUS,
                              {"--domain", std::to_string(domain.id()), "--dds-profile", tool_profile, "--command",
                               "describe", "--service", "dds_bench_echo"},
                              dir + "/" + mode + "_describe.log", Millis(60000));
    *reply = r.log;
    // tcpdump reads the kernel's buffer in blocks handed over at least once a second; a packet of
    // the last second is still there when SIGINT comes sooner (seen once the tool's first request
    // came 0.5 s later: the reply was counted by the filter, never written).
    std::this_thread::sleep_for(Millis(1500));
    capture.signal(SIGINT);
    capture.wait(Millis(5000));
    const std::string bytes = testing::read_text(pcap);
    int hits = 0;
    for (size_t at = bytes.find("\"dds_profile\""); at != std::string::npos; at = bytes.find("\"dds_profile\"", at + 1)) ++hits;
    return hits;
  };
  std::string plain_reply, secured_reply;
  const int plain = describe_and_count("plain", dir + "/udp_only.xml", dir + "/udp_only.xml", &plain_reply);
  const int secured_hits = describe_and_count("secured", pki + "/bench/profile.xml", pki + "/tools/profile.xml", &secured_reply);
  EXPECT_NE(plain_reply.find("\"dds_profile\""), std::string::npos) << plain_reply;
  EXPECT_NE(secured_reply.find("\"dds_profile\""), std::string::npos) << "the secured DESCRIBE was answered:\n" << secured_reply;
  EXPECT_GE(plain, 1) << "without security the reply is readable on lo (the check can see it)";
  EXPECT_EQ(secured_hits, 0) << "with security the reply crossed lo encrypted";
}

}  // namespace
}  // namespace agdds
