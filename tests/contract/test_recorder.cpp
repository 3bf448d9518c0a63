// Contract of agdds_record: with `dds_bench echo` running, the test publishes N BenchSamples;
// recorders running as their own processes (zstd / uncompressed with an include filter / one
// killed with SIGKILL) must hold every sample and every echo, with the IDL schemas, "cdr"
// channels carrying their QoS, and both timestamps. The files are read with our reader and, where
// node and the npm packages of tests/node exist, with the independent @mcap/core implementation.

#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <cstring>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>

#include "agdds/dds/time.hpp"
#include "agdds/mcap/reader.hpp"
#include "agdds/dds/cdr.hpp"
#include "agdds/testing/contract_harness.hpp"

namespace agdds {
namespace {

namespace fs = std::filesystem;
using dds::Millis;

constexpr int kSamples = 30;
constexpr size_t kPayloadBytes = 256 * 1024;

struct Recording {
  std::string zstd_file, plain_file, killed_file;
  std::string setup_error;
};

const mcap::Channel* channel_of(const mcap::Reader& r, const std::string& topic) {
  for (const auto& [id, ch] : r.channels())
    if (ch.topic == topic) return &ch;
  return nullptr;
}

// Bench pings and echoes readable in a recording that is still being written (0 while it cannot
// be read yet).
uint64_t flushed_bench_messages(const std::string& path) {
  try {
    mcap::Reader r(path);
    const mcap::Channel* ping = channel_of(r, dds::topics::bench_ping().name);
    const mcap::Channel* echo = channel_of(r, dds::topics::bench_echo().name);
    if (!ping || !echo) return 0;
    uint64_t n = 0;
    r.for_each_message([&](const mcap::Message& m) { n += m.channel_id == ping->id || m.channel_id == echo->id; });
    return n;
  } catch (const std::exception&) {
    return 0;
  }
}

Recording& recording() {
  static Recording r;
  return r;
}

class RecorderContract : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Recording& rec = recording();
    testing::DomainLease domain;
    const std::string dir = testing::make_temp_dir("recorder_contract");
    rec.zstd_file = dir + "/all_zstd.mcap";
    rec.plain_file = dir + "/bench_plain.mcap";
    rec.killed_file = dir + "/killed.mcap";
    dds::DdsOptions opts;
    opts.domain_id = domain.id();
    dds::Node node("contract_test", opts);
    dds::Reader<msg::ServiceStatus> status(node, dds::topics::service_status());
    testing::ServiceProcess echo_service(AGDDS_BIN_DDS_BENCH, "dds_bench_echo", domain.id(), {"echo"});
    std::string why;
    if (!echo_service.wait_ready(status, Millis(20000), &why)) {
      rec.setup_error = "dds_bench echo not ready: " + why;
      return;
    }
    testing::ServiceProcess zstd(AGDDS_BIN_AGDDS_RECORD, "recorder_zstd", domain.id(),
                                 {"-o", rec.zstd_file, "--compression", "zstd", "--chunk-size-mb", "1"});
    testing::ServiceProcess plain(AGDDS_BIN_AGDDS_RECORD, "recorder_plain", domain.id(),
                                  {"-o", rec.plain_file, "--include", "ag/bench/*"});
    testing::ServiceProcess killed(AGDDS_BIN_AGDDS_RECORD, "recorder_killed", domain.id(),
                                   {"-o", rec.killed_file, "--compression", "lz4", "--flush-interval-s", "0.1"});
    dds::Writer<msg::BenchSample> ping(node, dds::topics::bench_ping());
    dds::Reader<msg::BenchEcho> echoes(node, dds::topics::bench_echo(), nullptr, 1024);
    const std::string ping_topic = dds::topics::bench_ping().name, echo_topic = dds::topics::bench_echo().name;
    for (auto* r : {&zstd, &plain, &killed}) {
      for (const std::string& topic : {ping_topic, echo_topic}) {
        if (!testing::wait_for_log(r->child(), topic + " matched 1 writer", Millis(20000))) {
          rec.setup_error = r->service_name() + " did not match " + topic + "; log:\n" + r->log_tail();
          return;
        }
      }
    }
    if (!ping.wait_for_readers(4, Millis(10000)) || !echoes.wait_for_writers(1, Millis(10000))) {
      rec.setup_error = "the test's endpoints did not match the echo service and three recorders";
      return;
    }
    msg::BenchSample sample;
    sample.payload().resize(kPayloadBytes);
    for (int i = 1; i <= kSamples; ++i) {
      sample.seq(static_cast<uint64_t>(i));
      sample.send_time_ns(dds::monotonic_ns());
      for (size_t k = 0; k < kPayloadBytes; k += 4096) sample.payload()[k] = static_cast<uint8_t>(i);
      if (!ping.write(sample)) rec.setup_error = "write " + std::to_string(i) + " failed";
      std::this_thread::sleep_for(Millis(10));
    }
    ping.wait_for_acknowledgments(Millis(10000));
    int echoed = 0;
    while (echoed < kSamples && echoes.take(Millis(5000))) ++echoed;
    if (echoed != kSamples) rec.setup_error = "only " + std::to_string(echoed) + " echoes came back";
    // Let the last echoes reach the recorders and the killed one flush its chunk (0.1 s interval).
    // Under a loaded ctest the recorder may lag behind the test's own reader: wait (up to 15 s)
    // until its file holds every ping and echo before the kill, so what the kill is tested on is
    // a file whose last flushed chunk is complete, not the recorder's scheduling.
    std::this_thread::sleep_for(Millis(1000));
    for (int tries = 0; tries < 150 && flushed_bench_messages(rec.killed_file) < 2 * kSamples; ++tries)
      std::this_thread::sleep_for(Millis(100));
    killed.child().signal(SIGKILL);
    for (auto* r : {&zstd, &plain}) {
      r->child().signal(SIGINT);
      const auto rc = r->child().wait(Millis(15000));
      if (!rc || *rc != 0) rec.setup_error = r->service_name() + " did not exit 0 on SIGINT; log:\n" + r->log_tail();
    }
    killed.child().wait(Millis(5000));
  }

  void SetUp() override { ASSERT_TRUE(recording().setup_error.empty()) << recording().setup_error; }
};

// A recorded message's bytes as the BenchSample they carry, or nothing if they are not its CDR.
std::optional<msg::BenchSample> decode_bench_sample(const mcap::Message& m) {
  msg::BenchSample s;
  if (!dds::from_cdr<msg::BenchSamplePubSubType>(m.data, s)) return std::nullopt;
  return s;
}

// Checks the bench topics of a recording: counts, schema, encodings, QoS metadata, timestamps,
// and that every ping payload is the CDR of the sample that was sent.
void expect_bench_topics(const mcap::Reader& r) {
  const mcap::Channel* ping = channel_of(r, dds::topics::bench_ping().name);
  const mcap::Channel* echo = channel_of(r, dds::topics::bench_echo().name);
  ASSERT_TRUE(ping && echo);
  EXPECT_EQ(ping->message_encoding, "cdr");
  EXPECT_EQ(ping->metadata.at("qos_class"), "large");
  EXPECT_EQ(ping->metadata.at("reliability"), "RELIABLE");
  EXPECT_EQ(echo->metadata.at("qos_class"), "event");
  const mcap::Schema& schema = r.schemas().at(ping->schema_id);
  EXPECT_EQ(schema.name, "agdds::msg::BenchSample");
  EXPECT_EQ(schema.encoding, "omgidl");
  const std::string idl(schema.data.begin(), schema.data.end());
  EXPECT_NE(idl.find("struct BenchSample"), std::string::npos);
  EXPECT_NE(idl.find("struct Stamp"), std::string::npos) << "included common.idl is inlined";
  EXPECT_EQ(r.schemas().at(echo->schema_id).name, "agdds::msg::BenchEcho");

  std::set<uint64_t> seqs;
  uint64_t echoes = 0;
  r.for_each_message([&](const mcap::Message& m) {
    EXPECT_GT(m.publish_time_ns, 0u);
    EXPECT_GE(m.log_time_ns + 1000000, m.publish_time_ns) << "received before it was sent (beyond 1 ms)";
    if (m.channel_id == echo->id) ++echoes;
    if (m.channel_id != ping->id) return;
    const std::optional<msg::BenchSample> s = decode_bench_sample(m);
    ASSERT_TRUE(s) << "recorded bytes are not a BenchSample's CDR";
    EXPECT_EQ(s->payload().size(), kPayloadBytes);
    EXPECT_EQ(s->payload()[4096], static_cast<uint8_t>(s->seq()));
    seqs.insert(s->seq());
  });
  EXPECT_EQ(seqs.size(), static_cast<size_t>(kSamples));
  EXPECT_EQ(*seqs.begin(), 1u);
  EXPECT_EQ(*seqs.rbegin(), static_cast<uint64_t>(kSamples));
  EXPECT_EQ(echoes, static_cast<uint64_t>(kSamples));
  EXPECT_EQ(r.statistics().channel_message_counts.at(ping->id), static_cast<uint64_t>(kSamples));
  EXPECT_EQ(r.verify_message_indexes(), r.statistics().message_count);
}

TEST_F(RecorderContract, SigintClosesAFileWithSummaryHoldingEverySample) {
  mcap::Reader zstd(recording().zstd_file);
  EXPECT_TRUE(zstd.has_summary());
  EXPECT_EQ(zstd.channels().size(), dds::topics::all().size()) << "every catalogue topic gets a channel";
  for (const auto& c : zstd.chunk_indexes()) EXPECT_EQ(c.compression, "zstd");
  expect_bench_topics(zstd);

  mcap::Reader plain(recording().plain_file);
  EXPECT_TRUE(plain.has_summary());
  EXPECT_EQ(plain.channels().size(), 2u) << "--include ag/bench/* keeps only the bench topics";
  for (const auto& c : plain.chunk_indexes()) EXPECT_EQ(c.compression, "");
  expect_bench_topics(plain);
}

TEST_F(RecorderContract, KilledRecorderLeavesAFileReadableUpToItsLastChunk) {
  mcap::Reader killed(recording().killed_file);
  EXPECT_FALSE(killed.has_summary());
  EXPECT_FALSE(killed.recovery_note().empty());
  // Its chunks were flushed every 0.1 s and it was killed 1 s after the last sample.
  expect_bench_topics(killed);
}

// Where node and tests/node's packages exist: read the uncompressed file with @mcap/core (indexed reader through the summary, stream reader through every record with CRCs).
TEST_F(RecorderContract, IndependentMcapReaderSeesTheSameTopicsSchemasAndCounts) {
  std::string why_not;
  const fs::path module_dir = testing::node_modules_dir(&why_not);
  if (module_dir.empty()) GTEST_SKIP() << why_not;
  const std::string dir = testing::make_temp_dir("recorder_interop");
  const std::string script = dir + "/mcap_check.js";
  std::ofstream(script) << R"js(
const path = require("path");
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require(path.join(process.argv[2], "@mcap/core"));
async function main() {
  const buf = fs.readFileSync(process.argv[3]);
  const readable = { size: async () => BigInt(buf.length),
                     read: async (offset, size) => buf.subarray(Number(offset), Number(offset + size)) };
  const reader = await McapIndexedReader.Initialize({ readable });
  const topics = {};
  for (const ch of reader.channelsById.values()) {
    const schema = reader.schemasById.get(ch.schemaId);
    topics[ch.topic] = { count: 0, schema: schema ? schema.name : "", schema_encoding: schema ? schema.encoding : "",
                         message_encoding: ch.messageEncoding, qos_class: ch.metadata.get("qos_class") || "" };
  }
  for await (const m of reader.readMessages()) topics[reader.channelsById.get(m.channelId).topic].count++;
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(buf);
  let streamMessages = 0;
  for (let r; (r = stream.nextRecord()); ) if (r.type === "Message") streamMessages++;
  if (!stream.done()) throw new Error("stream reader did not reach the end of the file");
  console.log(JSON.stringify({ topics, stream_messages: streamMessages,
                               statistics_messages: Number(reader.statistics.messageCount) }));
}
main().catch((e) => { console.error("mcap_check: " + e.message); process.exit(1); });
)js";
  const std::string out = dir + "/out.json";
  const std::string cmd = "node '" + script + "' '" + module_dir.string() + "' '" + recording().plain_file + "' > '" + out +
                          "' 2> '" + dir + "/err.txt'";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "@mcap/core could not read the file: " << testing::read_text(dir + "/err.txt");
  const nlohmann::json j = nlohmann::json::parse(testing::read_text(out));
  const auto& ping = j.at("topics").at(dds::topics::bench_ping().name);
  EXPECT_EQ(ping.at("count"), kSamples);
  EXPECT_EQ(ping.at("schema"), "agdds::msg::BenchSample");
  EXPECT_EQ(ping.at("schema_encoding"), "omgidl");
  EXPECT_EQ(ping.at("message_encoding"), "cdr");
  EXPECT_EQ(ping.at("qos_class"), "large");
  EXPECT_EQ(j.at("topics").at(dds::topics::bench_echo().name).at("count"), kSamples);
  mcap::Reader ours(recording().plain_file);
  EXPECT_EQ(j.at("stream_messages").get<uint64_t>(), ours.statistics().message_count);
  EXPECT_EQ(j.at("statistics_messages").get<uint64_t>(), ours.statistics().message_count);
}


// One run: a recorder of ag/bench/* started, then `dds_bench run` (its own responder process) whose
// writers wait for two matched readers (--readers 2: the benchmark's own and the recorder's),
// because DDS gives a volatile writer's samples only to the readers matched when it writes. Then
// free-running at `rate_hz`, without waiting for acknowledgments. Returns the pings and echoes in
// the file; a failure of the run itself is a fatal assertion.
struct RunCounts {
  uint64_t pings = 0, echoes = 0;
  std::string recorder_log;
  bool bench_lost = false;  ///< dds_bench's own responder lost samples: the run says nothing of the recorder
  std::string bench_log;
};

void record_bench_run(int domain, const std::string& file, const std::string& name, int size_mb, int rate_hz, int count,
                      RunCounts* out) {
  testing::ServiceProcess rec(AGDDS_BIN_AGDDS_RECORD, "recorder_" + name, domain, {"-o", file, "--include", "ag/bench/*"});
  ASSERT_TRUE(testing::wait_for_log(rec.child(), "recorder: recording", Millis(20000))) << rec.log_tail();
  testing::ServiceProcess bench(AGDDS_BIN_DDS_BENCH, "dds_bench_run_" + name, domain,
                                {"run", "--sizes-mb", std::to_string(size_mb), "--rate-hz", std::to_string(rate_hz),
                                 "--count", std::to_string(count), "--readers", "2"});
  const auto rc = bench.child().wait(Millis(90000));
  ASSERT_TRUE(rc.has_value()) << "dds_bench run did not end; log:\n" << bench.log_tail();
  if (*rc == 2) {  // dds_bench's exit code when its own responder lost samples
    out->bench_lost = true;
    out->bench_log = bench.log_tail();
    return;
  }
  ASSERT_EQ(*rc, 0) << "dds_bench run failed; log:\n" << bench.log_tail();
  std::this_thread::sleep_for(Millis(300));  // the last echo reaches the recorder's queue
  rec.child().signal(SIGINT);
  const auto rec_rc = rec.child().wait(Millis(15000));
  ASSERT_TRUE(rec_rc && *rec_rc == 0) << rec.log_tail();

  const mcap::Reader r(file);
  const mcap::Channel* ping = channel_of(r, dds::topics::bench_ping().name);
  const mcap::Channel* echo = channel_of(r, dds::topics::bench_echo().name);
  ASSERT_TRUE(ping && echo) << name;
  std::map<uint16_t, uint64_t> counts;
  r.for_each_message([&](const mcap::Message& m) { ++counts[m.channel_id]; });
  out->pings = counts[ping->id];
  out->echoes = counts[echo->id];
  out->recorder_log = rec.log_tail();
}

// Nothing is lost once matched, at 10 MB/s, from the first sample: ten runs out of ten.
TEST(RecorderFromTheFirstSample, RecordsEveryPingAndEchoOfDdsBenchRunTenTimesInARow) {
  constexpr int kRuns = 10, kCount = 40;
  testing::DomainLease domain;
  const std::string dir = testing::make_temp_dir("recorder_first_sample");
  for (int run = 0; run < kRuns; ++run) {
    RunCounts c;
    // Seen in the suite on a fresh machine (2026-12-25, twice, never alone): dds_bench's own
    // responder lost its first sample ("Change 1 ... is overidden") after a ~3 s start-up stall,
    // so that run checks nothing of the recorder. It is said and tried once more; twice fails.
    for (int attempt = 0; attempt < 2; ++attempt) {
      c = RunCounts{};
      const std::string name = "first_" + std::to_string(run) + (attempt ? "_again" : "");
      ASSERT_NO_FATAL_FAILURE(record_bench_run(domain.id(), dir + "/" + name + ".mcap", name, 1, 10, kCount, &c));
      if (!c.bench_lost) break;
      std::printf("[ figures  ] run %d attempt %d: DDS_BENCH LOST SAMPLES ITSELF%s\n", run, attempt,
                  attempt == 0 ? ", trying once more" : "");
    }
    ASSERT_FALSE(c.bench_lost) << "dds_bench run lost samples itself twice; log:\n" << c.bench_log;
    EXPECT_EQ(c.pings, static_cast<uint64_t>(kCount)) << "run " << run << ": pings recorded; recorder log:\n" << c.recorder_log;
    EXPECT_EQ(c.echoes, static_cast<uint64_t>(kCount)) << "run " << run << ": echoes recorded; recorder log:\n" << c.recorder_log;
  }
}

// The sequence numbers of the BenchSamples of ag/bench/ping in `file`.
std::vector<uint64_t> bench_seqs(const std::string& file) {
  const mcap::Reader r(file);
  const mcap::Channel* ping = channel_of(r, dds::topics::bench_ping().name);
  std::vector<uint64_t> seqs;
  if (!ping) return seqs;
  r.for_each_message([&](const mcap::Message& m) {
    if (m.channel_id != ping->id) return;
    if (const auto s = decode_bench_sample(m)) seqs.push_back(s->seq());
  });
  return seqs;
}

// A recorder joining a free-running writer of 2 MiB samples at 80 Hz (160 MiB/s) mid-stream: from
// its first sample to the writer's last, every sample is in the file or was reported lost, exactly.
// The `large` class's writer history of 32 (0.4 s at 80 Hz) lets a recorder that falls behind
// catch up by repair; one starved for longer (beside two benchmark runs on this 2-core VM it lost
// 3-67 samples in 3 of 8 recordings) gets them reported by DDS's sample-lost status, and the
// recorder logs the count: a loss is never silent (docs/recording.md). Two runs here;
// `contract_recorder --gtest_filter='RecorderFreeRunning.*' --gtest_repeat=10` runs more.
// Under the suite's load Fast DDS sometimes refused one of the writer's writes (its history full
// while a reader repaired), which failed this test on the writer, not the recorder: the writer
// tries a refused write again (--write-retries), so only the recorder's side counts here.
TEST(RecorderFreeRunning, ARecorderJoiningA2MiBWriterAt80HzRecordsOrReportsEverySampleAfterItsFirst) {
  constexpr int kRuns = 2, kCount = 400;  // 5 s of writing
  testing::DomainLease domain;
  const std::string dir = testing::make_temp_dir("recorder_80hz");
  for (int run = 0; run < kRuns; ++run) {
    SCOPED_TRACE("run " + std::to_string(run));
    const std::string file = dir + "/run" + std::to_string(run) + ".mcap";
    // The writer stall of docs/recording.md (dds_bench's every write refused once the recorder
    // has 32 samples; cause not found, seen in sessions 14-16, once in a fresh-clone CI run) is a
    // defect of its own: it is printed and the run tried once more, so that this test keeps
    // checking the recorder; two stalls in a row fail it.
    std::unique_ptr<testing::ServiceProcess> bench, rec;
    std::optional<int> rc;
    for (int attempt = 0; attempt < 2 && !rc; ++attempt) {
      if (attempt > 0) {
        rec.reset();
        bench.reset();
        fs::remove(file);
      }
      bench = std::make_unique<testing::ServiceProcess>(
          AGDDS_BIN_DDS_BENCH, "dds_bench_80hz_" + std::to_string(run) + "_" + std::to_string(attempt), domain.id(),
          std::vector<std::string>{"run", "--sizes-mb", "2", "--rate-hz", "80", "--count", std::to_string(kCount),
                                   "--write-retries", "50"});
      // The benchmark writes about 1.5 s after it starts (its responder's discovery); the recorder
      // joins after that, mid-stream.
      std::this_thread::sleep_for(Millis(2000));
      rec = std::make_unique<testing::ServiceProcess>(
          AGDDS_BIN_AGDDS_RECORD, "recorder_80hz_" + std::to_string(run) + "_" + std::to_string(attempt), domain.id(),
          std::vector<std::string>{"-o", file, "--include", "ag/bench/ping"});
      rc = bench->child().wait(Millis(45000));
      if (!rc)
        std::printf("[ figures  ] run %d attempt %d: THE WRITER STALLED (dds_bench's writes refused for 45 s; "
                    "docs/recording.md)%s\n", run, attempt, attempt == 0 ? ", trying once more" : "");
      // dds_bench's own responder can lose samples too (seen in a fresh-clone CI run on
      // 2026-12-25: "overtook reader in datasharing pool", 236 of 400 lost at its start), which
      // says nothing of the recorder: said and tried once more, as above.
      if (rc && *rc == 2 && attempt == 0) {
        std::printf("[ figures  ] run %d attempt %d: DDS_BENCH LOST SAMPLES ITSELF, trying once more\n", run, attempt);
        rc.reset();
      }
    }
    ASSERT_TRUE(rc.has_value()) << "dds_bench run did not end twice; log:\n" << bench->log_tail() << "\nrecorder log:\n"
                                << rec->log_tail();
    ASSERT_EQ(*rc, 0) << "dds_bench run lost samples itself; log:\n" << bench->log_tail();
    rec->child().signal(SIGINT);
    const auto rec_rc = rec->child().wait(Millis(15000));
    ASSERT_TRUE(rec_rc && *rec_rc == 0) << rec->log_tail();

    std::vector<uint64_t> seqs = bench_seqs(file);
    std::sort(seqs.begin(), seqs.end());
    ASSERT_FALSE(seqs.empty()) << "the recorder got nothing; log:\n" << rec->log_tail();
    std::vector<uint64_t> missing;
    for (uint64_t q = seqs.front(), k = 0; q <= static_cast<uint64_t>(kCount); ++q) {
      while (k < seqs.size() && seqs[k] < q) ++k;
      if (k == seqs.size() || seqs[k] != q) missing.push_back(q);
    }
    const std::string log = rec->log_tail();
    std::smatch m;
    const std::size_t reported_lost =
        std::regex_search(log, m, std::regex("([0-9]+) samples were LOST")) ? std::stoul(m[1].str()) : 0;
    std::printf("[ figures  ] run %d: recorded seq %llu..%llu of 1..%d, %zu missing after the first, %zu reported lost\n",
                run, static_cast<unsigned long long>(seqs.front()), static_cast<unsigned long long>(seqs.back()), kCount,
                missing.size(), reported_lost);
    EXPECT_GT(seqs.front(), 1u) << "the recorder should join mid-stream, or this shows nothing";
    EXPECT_GE(seqs.size(), 80u) << "less than 1 s recorded";
    EXPECT_EQ(missing.size(), reported_lost) << "every sample missing from the file must be reported lost, and only those; "
                                             << missing.size() << " missing, the first "
                                             << (missing.empty() ? 0 : missing.front()) << "; recorder log:\n" << log;
    EXPECT_EQ(log.find("DROPPED"), std::string::npos) << "the recorder's own write queue dropped samples:\n" << log;
    // About 600 MB per run: kept only when the run failed.
    if (!::testing::Test::HasFailure()) fs::remove(file);
  }
  std::error_code ignored;
  fs::remove(dir, ignored);  // only when empty: a failed run's file stays for inspection
}

}  // namespace
}  // namespace agdds
