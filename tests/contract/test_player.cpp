// Contract of agdds_play: an MCAP file written with our writer (BenchSample CDR as the recorder
// stores it, encapsulation included, at known log times) is replayed by agdds_play running as its
// own process; the test receives with typed readers and checks order, content, timing (--rate),
// topic filters, --start-offset, stepping from stdin, and a live recorder -> player round trip.

#include <gtest/gtest.h>
#include <signal.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <sstream>

#include "agdds/dds/time.hpp"
#include "agdds/mcap/writer.hpp"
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

template <class Type, class T>
std::vector<uint8_t> serialize(const T& sample) {
  Type type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(const_cast<T*>(&sample))());
  EXPECT_TRUE(type.serialize(const_cast<T*>(&sample), &payload));
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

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
    msgs.push_back({kBaseNs + (i - 1) * kIntervalNs, {ping, serialize<msg::BenchSamplePubSubType>(s)}});
  }
  for (int i = 1; i <= kEchoes; ++i) {
    msg::BenchEcho e;
    e.seq(static_cast<uint64_t>(i));
    e.payload_bytes(7);
    msgs.push_back({kBaseNs + (i - 1) * kEchoIntervalNs + 1, {echo, serialize<msg::BenchEchoPubSubType>(e)}});
  }
  std::stable_sort(msgs.begin(), msgs.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  uint32_t seq[2] = {0, 0};
  for (const auto& [t, cm] : msgs)
    w.write(cm.first, seq[cm.first]++, t, t, cm.second.data(), cm.second.size());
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
