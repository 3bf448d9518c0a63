// Contract of agdds_play: an MCAP file written with our writer (BenchSample CDR as the recorder
// stores it, encapsulation included, at known log times) is replayed by agdds_play running as its
// own process; the test receives with typed readers and checks order, content, timing (--rate),
// topic filters, --start-offset, stepping from stdin, and a live recorder -> player round trip.
// The guard: with a real service (dds_bench echo, built on the service kit) live on the domain
// the player names it and refuses unless --force; recorded heartbeats and lifecycle commands are
// replayed only with --include-status.

#include <gtest/gtest.h>
#include <signal.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>

#include "agdds/dds/time.hpp"
#include "agdds/mcap/writer.hpp"
#include "agdds/dds/cdr.hpp"
#include "agdds/testing/contract_harness.hpp"

namespace agdds {
namespace {

using dds::Millis;

constexpr int kSamples = 30;
constexpr uint64_t kIntervalNs = 40'000'000;  // 40 ms between recorded pings
constexpr int kEchoes = 5;
constexpr uint64_t kEchoIntervalNs = 200'000'000;
constexpr size_t kPayloadBytes = 1000;
constexpr uint64_t kBaseNs = 1'700'000'000'000'000'000ull;  // log time of the first message


uint8_t payload_byte(uint64_t seq, size_t k) { return static_cast<uint8_t>(seq * 31 + k); }

// Pings seq 1..kSamples at kBaseNs + (seq-1) * 40 ms on ag/bench/ping ("large"), and echoes
// 1..kEchoes every 200 ms on ag/bench/echo ("event"), channel metadata as agdds_record writes it.
std::string write_recording(const std::string& dir) {
  const std::string path = dir + "/synthetic.mcap";
  mcap::Writer w(path);
  const std::string idl = "struct BenchSample {};";
  const uint16_t s1 = w.add_schema("agdds::msg::BenchSample", "omgidl", std::vector<uint8_t>(idl.begin(), idl.end()));
  const uint16_t s2 = w.add_schema("agdds::msg::BenchEcho", "omgidl", std::vector<uint8_t>(idl.begin(), idl.end()));
  const uint16_t ping = w.add_channel(s1, dds::topics::bench_ping().name, "cdr",
                                      {{"qos_class", "large"}, {"type_name", "agdds::msg::BenchSample"}});
  const uint16_t echo = w.add_channel(s2, dds::topics::bench_echo().name, "cdr",
                                      {{"qos_class", "event"}, {"type_name", "agdds::msg::BenchEcho"}});
  std::vector<std::pair<uint64_t, std::pair<uint16_t, std::vector<uint8_t>>>> msgs;
  for (int i = 1; i <= kSamples; ++i) {
    msg::BenchSample s;
    s.seq(static_cast<uint64_t>(i));
    s.send_time_ns(i);
    s.payload().resize(kPayloadBytes);
    for (size_t k = 0; k < kPayloadBytes; ++k) s.payload()[k] = payload_byte(s.seq(), k);
    msgs.push_back({kBaseNs + (i - 1) * kIntervalNs, {ping, dds::to_cdr<msg::BenchSamplePubSubType>(s)}});
  }
  for (int i = 1; i <= kEchoes; ++i) {
    msg::BenchEcho e;
    e.seq(static_cast<uint64_t>(i));
    e.payload_bytes(7);
    msgs.push_back({kBaseNs + (i - 1) * kEchoIntervalNs + 1, {echo, dds::to_cdr<msg::BenchEchoPubSubType>(e)}});
  }
  std::stable_sort(msgs.begin(), msgs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  uint32_t seq[2] = {0, 0};
  for (const auto& [t, cm] : msgs)
    w.write(cm.first, seq[cm.first]++, t, t, cm.second.data(), cm.second.size());
  w.close();
  return path;
}

// A recording of the lifecycle topics as agdds_record writes them: 3 heartbeats of a recorded
// service "recorded_svc" on ag/service/status, a PING to it and its reply on the command topics,
// and 5 pings on ag/bench/ping (played in any case: they show the player did play).
std::string write_lifecycle_recording(const std::string& dir) {
  const std::string path = dir + "/lifecycle.mcap";
  mcap::Writer w(path);
  const std::string idl = "struct X {};";
  const std::vector<uint8_t> schema(idl.begin(), idl.end());
  auto channel = [&](const std::string& topic, const std::string& type, const std::string& qos) {
    return w.add_channel(w.add_schema(type, "omgidl", schema), topic, "cdr", {{"qos_class", qos}, {"type_name", type}});
  };
  const uint16_t status = channel(dds::topics::service_status().name, "agdds::msg::ServiceStatus", "status");
  const uint16_t request =
      channel(dds::topics::service_command_request().name, "agdds::msg::ServiceCommandRequest", "request");
  const uint16_t reply = channel(dds::topics::service_command_reply().name, "agdds::msg::ServiceCommandReply", "reply");
  const uint16_t ping = channel(dds::topics::bench_ping().name, "agdds::msg::BenchSample", "large");
  uint64_t t = kBaseNs;
  auto put = [&](uint16_t ch, uint32_t seq, const std::vector<uint8_t>& bytes) {
    t += 20'000'000;
    w.write(ch, seq, t, t, bytes.data(), bytes.size());
  };
  for (uint32_t i = 0; i < 3; ++i) {
    msg::ServiceStatus st;
    st.service_name("recorded_svc");
    st.instance_id("recorded-host:4242");
    st.state(msg::SERVICE_READY);
    st.heartbeat_seq(i);
    st.pid(4242);
    put(status, i, dds::to_cdr<msg::ServiceStatusPubSubType>(st));
  }
  msg::ServiceCommandRequest cmd;
  cmd.request().client_id("recorded-client");
  cmd.request().request_id(1);
  cmd.service_name("recorded_svc");
  cmd.command(msg::COMMAND_PING);
  put(request, 0, dds::to_cdr<msg::ServiceCommandRequestPubSubType>(cmd));
  msg::ServiceCommandReply rep;
  rep.reply().client_id("recorded-client");
  rep.reply().request_id(1);
  rep.service_name("recorded_svc");
  put(reply, 0, dds::to_cdr<msg::ServiceCommandReplyPubSubType>(rep));
  for (uint32_t i = 1; i <= 5; ++i) {
    msg::BenchSample b;
    b.seq(i);
    b.payload().resize(kPayloadBytes);
    for (size_t k = 0; k < kPayloadBytes; ++k) b.payload()[k] = payload_byte(i, k);
    put(ping, i - 1, dds::to_cdr<msg::BenchSamplePubSubType>(b));
  }
  w.close();
  return path;
}

struct Received {
  uint64_t seq;
  int64_t at_ns;  // monotonic receive time
  bool payload_ok;
};

class PlayerContract : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::make_temp_dir("player_contract");
    file_ = write_recording(dir_);
    dds::DdsOptions opts;
    opts.domain_id = domain_.id();
    node_ = std::make_unique<dds::Node>("contract_test", opts);
    pings_ = std::make_unique<dds::Reader<msg::BenchSample>>(*node_, dds::topics::bench_ping(), [this](const msg::BenchSample& s) {
      bool ok = s.payload().size() == kPayloadBytes;
      for (size_t k = 0; ok && k < s.payload().size(); ++k) ok = s.payload()[k] == payload_byte(s.seq(), k);
      std::lock_guard<std::mutex> lock(mutex_);
      received_.push_back({s.seq(), dds::monotonic_ns(), ok});
    });
    echoes_ = std::make_unique<dds::Reader<msg::BenchEcho>>(*node_, dds::topics::bench_echo(), nullptr, 1024);
  }

  // Runs agdds_play to completion; returns its exit code (-1 on timeout) and keeps its log.
  int play(const std::string& file, std::vector<std::string> args, const std::string& name) {
    args.insert(args.begin(), file);
    testing::ServiceProcess p(AGDDS_BIN_AGDDS_PLAY, name, domain_.id(), args);
    const auto rc = p.child().wait(Millis(60000));
    log_ = testing::read_text(p.child().log_file());
    return rc ? *rc : -1;
  }

  std::vector<Received> received(size_t expect) {
    dds::poll_until([&] {
      std::lock_guard<std::mutex> lock(mutex_);
      return received_.size() >= expect;
    }, Millis(3000));
    std::this_thread::sleep_for(Millis(200));  // anything extra would show up here
    std::lock_guard<std::mutex> lock(mutex_);
    return received_;
  }

  static double span_s(const std::vector<Received>& r) {
    return r.size() < 2 ? 0.0 : static_cast<double>(r.back().at_ns - r.front().at_ns) * 1e-9;
  }

  testing::DomainLease domain_;
  std::string dir_, file_, log_;
  std::unique_ptr<dds::Node> node_;
  std::mutex mutex_;
  std::vector<Received> received_;
  std::unique_ptr<dds::Reader<msg::BenchSample>> pings_;
  std::unique_ptr<dds::Reader<msg::BenchEcho>> echoes_;
};

constexpr double kRecordedSpanS = (kSamples - 1) * kIntervalNs * 1e-9;  // 1.16 s

TEST_F(PlayerContract, EveryMessageArrivesInOrderWithItsPayloadAndOriginalTiming) {
  ASSERT_EQ(play(file_, {"--include", "ag/bench/ping", "--wait-readers-s", "10"}, "player_all"), 0) << log_;
  const auto r = received(kSamples);
  ASSERT_EQ(r.size(), static_cast<size_t>(kSamples)) << log_;
  for (int i = 0; i < kSamples; ++i) {
    EXPECT_EQ(r[i].seq, static_cast<uint64_t>(i + 1));
    EXPECT_TRUE(r[i].payload_ok) << "seq " << r[i].seq;
  }
  EXPECT_NEAR(span_s(r), kRecordedSpanS, 0.15) << log_;
  EXPECT_NE(log_.find("progress: 30/30 sent"), std::string::npos) << log_;
  EXPECT_NE(log_.find("timing error |actual - scheduled| p50"), std::string::npos) << log_;
  EXPECT_EQ(log_.find("live on domain"), std::string::npos) << "no service is live here:\n" << log_;
  std::printf("%s", log_.c_str());
}

TEST_F(PlayerContract, RateTwoHalvesTheDuration) {
  ASSERT_EQ(play(file_, {"--include", "ag/bench/ping", "--rate", "2", "--wait-readers-s", "10"}, "player_rate2"), 0) << log_;
  const auto r = received(kSamples);
  ASSERT_EQ(r.size(), static_cast<size_t>(kSamples)) << log_;
  EXPECT_NEAR(span_s(r), kRecordedSpanS / 2, 0.1) << log_;
}

TEST_F(PlayerContract, IncludeOfAnotherTopicSendsNoPing) {
  ASSERT_EQ(play(file_, {"--include", "ag/bench/echo", "--wait-readers-s", "10"}, "player_echo_only"), 0) << log_;
  int echoes = 0;
  while (echoes < kEchoes && echoes_->take(Millis(3000))) ++echoes;
  EXPECT_EQ(echoes, kEchoes) << log_;
  EXPECT_TRUE(received(1).empty()) << "a ping was played although only ag/bench/echo was included";
  // Excluding the pings is the same selection.
  ASSERT_EQ(play(file_, {"--exclude", "ag/bench/p*", "--wait-readers-s", "10"}, "player_exclude"), 0) << log_;
  EXPECT_TRUE(received(1).empty());
}

TEST_F(PlayerContract, StartOffsetSkipsTheEarlyMessages) {
  // Pings are 40 ms apart from t = 0: an offset of 0.5 s keeps seq 14 (0.52 s) to 30.
  ASSERT_EQ(play(file_, {"--include", "ag/bench/ping", "--start-offset", "0.5", "--wait-readers-s", "10"},
                 "player_offset"), 0) << log_;
  const auto r = received(kSamples - 13);
  ASSERT_EQ(r.size(), static_cast<size_t>(kSamples - 13)) << log_;
  for (size_t i = 0; i < r.size(); ++i) EXPECT_EQ(r[i].seq, 14 + i);
}

TEST_F(PlayerContract, StartPausedStepsOneMessagePerCommandFromStdin) {
  const std::string log = dir_ + "/player_paused.log";
  const std::string cmd = std::string("exec '") + AGDDS_BIN_AGDDS_PLAY + "' '" + file_ + "' --domain " +
                          std::to_string(domain_.id()) + " --include ag/bench/ping --start-paused --wait-readers-s 10 > '" +
                          log + "' 2>&1";
  FILE* in = ::popen(cmd.c_str(), "w");
  ASSERT_NE(in, nullptr);
  ASSERT_TRUE(dds::poll_until([&] { return testing::read_text(log).find("paused:") != std::string::npos; }, Millis(15000)))
      << testing::read_text(log);
  std::this_thread::sleep_for(Millis(300));
  EXPECT_TRUE(received(0).empty()) << "sent while paused";
  std::fputs("s\n", in);
  std::fflush(in);
  auto r = received(1);
  ASSERT_EQ(r.size(), 1u) << testing::read_text(log);
  EXPECT_EQ(r[0].seq, 1u);
  std::fputs(" \n", in);
  std::fflush(in);
  r = received(2);
  ASSERT_EQ(r.size(), 2u) << testing::read_text(log);
  EXPECT_EQ(r[1].seq, 2u);
  std::fputs("q\n", in);
  std::fflush(in);
  const int status = ::pclose(in);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << testing::read_text(log);
  EXPECT_EQ(received(3).size(), 2u) << "quit while paused sends nothing more";
  EXPECT_NE(testing::read_text(log).find("2 stepped"), std::string::npos) << testing::read_text(log);
}

TEST_F(PlayerContract, SigintStopsPlaybackCleanly) {
  testing::ServiceProcess p(AGDDS_BIN_AGDDS_PLAY, "player_sigint", domain_.id(),
                            {file_, "--include", "ag/bench/ping", "--rate", "0.1", "--wait-readers-s", "10"});
  ASSERT_TRUE(dds::poll_until([&] { std::lock_guard<std::mutex> l(mutex_); return !received_.empty(); }, Millis(15000)));
  p.child().signal(SIGINT);
  const auto rc = p.child().wait(Millis(10000));
  ASSERT_TRUE(rc.has_value());
  EXPECT_EQ(*rc, 0) << p.log_tail();
  EXPECT_NE(testing::read_text(p.child().log_file()).find("(stopped by signal)"), std::string::npos) << p.log_tail();
  EXPECT_LT(received(kSamples).size(), static_cast<size_t>(kSamples));
}

// "q" ends the run and the summary says so (it used to say "stopped by signal").
TEST_F(PlayerContract, QuitFromStdinIsReportedAsQ) {
  const std::string log = dir_ + "/player_q.log";
  const std::string cmd = std::string("exec '") + AGDDS_BIN_AGDDS_PLAY + "' '" + file_ + "' --domain " +
                          std::to_string(domain_.id()) + " --include ag/bench/ping --start-paused --wait-readers-s 10 > '" +
                          log + "' 2>&1";
  FILE* in = ::popen(cmd.c_str(), "w");
  ASSERT_NE(in, nullptr);
  ASSERT_TRUE(dds::poll_until([&] { return testing::read_text(log).find("paused:") != std::string::npos; }, Millis(15000)))
      << testing::read_text(log);
  std::fputs("q\n", in);
  std::fflush(in);
  const int status = ::pclose(in);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << testing::read_text(log);
  EXPECT_NE(testing::read_text(log).find("(stopped by q)"), std::string::npos) << testing::read_text(log);
  EXPECT_EQ(testing::read_text(log).find("stopped by signal"), std::string::npos) << testing::read_text(log);
}

// --start-paused with stdin at its end (ServiceProcess gives the child /dev/null): no command can
// ever come, so the player says so and plays everything instead of staying paused until a signal.
TEST_F(PlayerContract, StartPausedWithStdinAtEndOfFilePlaysInsteadOfHanging) {
  testing::ServiceProcess p(AGDDS_BIN_AGDDS_PLAY, "player_paused_eof", domain_.id(),
                            {file_, "--include", "ag/bench/ping", "--start-paused", "--wait-readers-s", "10"});
  const auto rc = p.child().wait(Millis(20000));
  ASSERT_TRUE(rc.has_value()) << "still paused 20 s later:\n" << p.log_tail();
  EXPECT_EQ(*rc, 0) << p.log_tail();
  EXPECT_NE(testing::read_text(p.child().log_file()).find("stdin closed (end of file) while paused"), std::string::npos)
      << p.log_tail();
  EXPECT_EQ(received(kSamples).size(), static_cast<size_t>(kSamples)) << p.log_tail();
}

// A real service of ours (dds_bench echo: the service kit's heartbeats) live on the domain: the
// player names it and refuses with exit code 3, sending nothing; --force plays everything.
TEST_F(PlayerContract, LiveServiceOnTheDomainMakesThePlayerRefuseUnlessForced) {
  dds::Reader<msg::ServiceStatus> status(*node_, dds::topics::service_status());
  testing::ServiceProcess echo(AGDDS_BIN_DDS_BENCH, "dds_bench_echo", domain_.id(), {"echo"});
  std::string why;
  ASSERT_TRUE(echo.wait_ready(status, Millis(20000), &why)) << why;
  const std::string pid = std::to_string(echo.child().pid());

  ASSERT_EQ(play(file_, {"--include", "ag/bench/ping", "--wait-readers-s", "10"}, "player_refused"), 3) << log_;
  EXPECT_NE(log_.find("1 service of ours is live on domain " + std::to_string(domain_.id()) + ": dds_bench_echo ("),
            std::string::npos) << log_;
  // The state is the one the player heard first: STARTING when the service's first heartbeat
  // reaches it before READY does (CI saw that once), so only the instance is asserted.
  EXPECT_NE(log_.find(":" + pid + ", "), std::string::npos) << "names the instance (host:pid):\n" << log_;
  EXPECT_NE(log_.find("refusing to play"), std::string::npos) << log_;
  EXPECT_NE(log_.find("--force"), std::string::npos) << "says how to play anyway:\n" << log_;
  EXPECT_EQ(log_.find("playing 30 messages"), std::string::npos) << "refused before playing:\n" << log_;
  EXPECT_TRUE(received(1).empty()) << "a refused player sent a message";

  EXPECT_FALSE(echoes_->take(Millis(200))) << "the live service got a ping from a refused player";

  // Forced, it plays. The recorded echoes (payload_bytes 7) have one reader, this test's, which the
  // player waits for: all 5 arrive. The pings reach the live service, which echoes them with its
  // own payload_bytes (1000). Not every ping is asserted: the player waits for one matched reader
  // per topic, and with two on ag/bench/ping the first pings after matching can be lost (the
  // "large" class's early loss, docs/recording.md, Measured). At rate 0.25 the pings span 4.6 s
  // rather than 1.2 s, so that the service's reader matches before the last ones even when the
  // suite loads both cores (CI once saw none of them arrive at rate 1).
  ASSERT_TRUE(echoes_->wait_for_writers(1, Millis(10000)));
  ASSERT_EQ(play(file_, {"--wait-readers-s", "10", "--force", "--rate", "0.25"}, "player_forced"), 0) << log_;
  EXPECT_NE(log_.find("--force: playing onto domain"), std::string::npos) << log_;
  EXPECT_NE(log_.find("dds_bench_echo ("), std::string::npos) << "the warning names it too:\n" << log_;
  EXPECT_NE(log_.find("progress: 35/35 sent"), std::string::npos) << log_;
  std::vector<uint64_t> recorded_echoes;
  size_t service_echoes = 0;
  while (auto e = echoes_->take(Millis(2000))) {
    if (e->payload_bytes() == 7)
      recorded_echoes.push_back(e->seq());
    else
      ++service_echoes;
  }
  EXPECT_EQ(recorded_echoes, (std::vector<uint64_t>{1, 2, 3, 4, 5})) << log_;
  EXPECT_GE(service_echoes, 1u) << "no replayed ping reached the live service:\n" << log_ << echo.log_tail();
  EXPECT_EQ(echo.stop(), 0) << echo.log_tail();
}

// Recorded heartbeats and lifecycle commands stay off the domain by default (a reader of each
// hears nothing while the pings of the same file arrive); --include-status replays them.
TEST_F(PlayerContract, StatusAndLifecycleTopicsAreReplayedOnlyWithIncludeStatus) {
  const std::string file = write_lifecycle_recording(dir_);
  dds::Reader<msg::ServiceStatus> status(*node_, dds::topics::service_status(), nullptr, 64);
  dds::Reader<msg::ServiceCommandRequest> commands(*node_, dds::topics::service_command_request(), nullptr, 64);
  dds::Reader<msg::ServiceCommandReply> replies(*node_, dds::topics::service_command_reply(), nullptr, 64);

  ASSERT_EQ(play(file, {"--wait-readers-s", "10"}, "player_no_status"), 0) << log_;
  EXPECT_EQ(received(5).size(), 5u) << "the pings are played:\n" << log_;
  EXPECT_FALSE(status.take(Millis(500))) << "a recorded heartbeat was replayed by default:\n" << log_;
  EXPECT_FALSE(commands.take(Millis(100))) << "a recorded lifecycle command was replayed by default";
  EXPECT_FALSE(replies.take(Millis(100))) << "a recorded command reply was replayed by default";
  EXPECT_EQ(status.matched_writers(), 0) << "the player made no status writer";
  for (const char* topic : {"ag/service/status", "ag/service/command/request", "ag/service/command/reply"})
    EXPECT_NE(log_.find(std::string("not replaying ") + topic), std::string::npos) << topic << "\n" << log_;
  EXPECT_NE(log_.find("--include-status replays them"), std::string::npos) << log_;
  // An --include that names the status topic does not bypass the default either.
  ASSERT_EQ(play(file, {"--include", "ag/service/*", "--wait-readers-s", "1"}, "player_include_glob"), 0) << log_;
  EXPECT_FALSE(status.take(Millis(300))) << log_;
  EXPECT_NE(log_.find("nothing to play"), std::string::npos) << log_;

  {
    std::lock_guard<std::mutex> lock(mutex_);
    received_.clear();
  }
  ASSERT_EQ(play(file, {"--include-status", "--wait-readers-s", "10"}, "player_with_status"), 0) << log_;
  std::vector<uint64_t> beats;
  while (auto st = status.take(Millis(2000))) {
    EXPECT_EQ(st->service_name(), "recorded_svc");
    EXPECT_EQ(st->instance_id(), "recorded-host:4242");
    beats.push_back(st->heartbeat_seq());
  }
  EXPECT_EQ(beats, (std::vector<uint64_t>{0, 1, 2})) << log_;
  const auto cmd = commands.take(Millis(2000));
  ASSERT_TRUE(cmd) << log_;
  EXPECT_EQ(cmd->service_name(), "recorded_svc");
  EXPECT_EQ(cmd->command(), msg::COMMAND_PING);
  const auto rep = replies.take(Millis(2000));
  ASSERT_TRUE(rep) << log_;
  EXPECT_EQ(rep->reply().request_id(), 1u);
  EXPECT_EQ(received(5).size(), 5u) << log_;
}

// agdds_record records live BenchSamples; agdds_play replays that file; the same seqs arrive.
TEST_F(PlayerContract, RecorderToPlayerRoundTripGivesTheSameSamples) {
  const std::string recorded = dir_ + "/live.mcap";
  {
    testing::ServiceProcess rec(AGDDS_BIN_AGDDS_RECORD, "recorder_live", domain_.id(),
                                {"-o", recorded, "--include", "ag/bench/ping"});
    dds::Writer<msg::BenchSample> ping(*node_, dds::topics::bench_ping());
    ASSERT_TRUE(ping.wait_for_readers(2, Millis(20000))) << rec.log_tail();  // our reader and the recorder
    ASSERT_TRUE(testing::wait_for_log(rec.child(), "matched 1 writer", Millis(20000))) << rec.log_tail();
    for (int i = 1; i <= 10; ++i) {
      msg::BenchSample s;
      s.seq(static_cast<uint64_t>(i));
      s.payload().resize(kPayloadBytes);
      for (size_t k = 0; k < kPayloadBytes; ++k) s.payload()[k] = payload_byte(s.seq(), k);
      ASSERT_TRUE(ping.write(s));
      std::this_thread::sleep_for(Millis(20));
    }
    ping.wait_for_acknowledgments(Millis(10000));
    std::this_thread::sleep_for(Millis(300));
    rec.child().signal(SIGINT);
    const auto rc = rec.child().wait(Millis(15000));
    ASSERT_TRUE(rc && *rc == 0) << rec.log_tail();
  }
  ASSERT_EQ(received(10).size(), 10u) << "live samples";
  {
    std::lock_guard<std::mutex> lock(mutex_);
    received_.clear();
  }
  ASSERT_EQ(play(recorded, {"--wait-readers-s", "10"}, "player_roundtrip"), 0) << log_;
  const auto r = received(10);
  ASSERT_EQ(r.size(), 10u) << log_;
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(r[i].seq, static_cast<uint64_t>(i + 1));
    EXPECT_TRUE(r[i].payload_ok);
  }
}

}  // namespace
}  // namespace agdds
