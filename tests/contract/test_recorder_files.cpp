// Contract of agdds_record's files beyond one closed file:
// - split by size and by duration: two recorders of the same live BenchSamples write numbered
//   parts; every part is a complete MCAP (schemas, channels, summary) readable by our reader and,
//   where node and tests/node's npm packages exist, by @mcap/core; the parts together hold each sample exactly once; and
//   agdds_play replays the directory of parts as one recording;
// - a full disk: a recorder writing onto a 3 MiB tmpfs (mounted in a private mount namespace the
//   test creates with unshare) stops with a clear error and exit code 1, and its file reads up to
//   the last complete chunk;
// - a disk slower than DDS: a recorder writing into a FIFO that nobody reads fills its bounded write
//   queue, drops and counts the samples beyond it, and once the FIFO is drained closes a complete
//   file holding exactly the samples it did not drop.

#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "agdds/dds/time.hpp"
#include "agdds/mcap/reader.hpp"
#include "agdds/mcap/recording_files.hpp"
#include "agdds/dds/cdr.hpp"
#include "agdds/testing/contract_harness.hpp"

namespace agdds {
namespace {

namespace fs = std::filesystem;
using dds::Millis;

constexpr int kSamples = 30;
constexpr size_t kPayloadBytes = 256 * 1024;

msg::BenchSample sample(int seq) {
  msg::BenchSample s;
  s.seq(static_cast<uint64_t>(seq));
  s.send_time_ns(dds::monotonic_ns());
  s.payload().resize(kPayloadBytes);
  for (size_t k = 0; k < kPayloadBytes; k += 4096) s.payload()[k] = static_cast<uint8_t>(seq);
  return s;
}

// The seq of a recorded ping; fails the test when the bytes are not the CDR of what was sent.
uint64_t ping_seq(const mcap::Message& m) {
  msg::BenchSample s;
  EXPECT_TRUE(dds::from_cdr<msg::BenchSamplePubSubType>(m.data, s)) << "recorded bytes are not a BenchSample's CDR";
  EXPECT_EQ(s.payload().size(), kPayloadBytes);
  EXPECT_EQ(s.payload()[4096], static_cast<uint8_t>(s.seq()));
  return s.seq();
}

struct PartInfo {
  std::string path;
  std::vector<uint64_t> seqs;  ///< in file order
  uint64_t first_log_ns = 0, last_log_ns = 0;
  uint64_t file_bytes = 0;
};

// Reads every part with our reader and checks it is complete and self-contained.
std::vector<PartInfo> read_parts(const std::vector<std::string>& files) {
  std::vector<PartInfo> parts;
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const mcap::Reader r(f);
    EXPECT_TRUE(r.has_summary()) << r.recovery_note();
    EXPECT_EQ(r.channels().size(), 1u);
    EXPECT_EQ(r.schemas().size(), 1u);
    const mcap::Channel& ch = r.channels().begin()->second;
    EXPECT_EQ(ch.topic, dds::topics::bench_ping().name);
    EXPECT_EQ(ch.metadata.at("qos_class"), "large");
    EXPECT_EQ(r.schemas().at(ch.schema_id).name, "agdds::msg::BenchSample");
    EXPECT_EQ(r.verify_message_indexes(), r.statistics().message_count);
    PartInfo p{f, {}, 0, 0, r.file_size()};
    r.for_each_message([&](const mcap::Message& m) {
      if (p.seqs.empty()) p.first_log_ns = m.log_time_ns;
      p.last_log_ns = m.log_time_ns;
      p.seqs.push_back(ping_seq(m));
    });
    EXPECT_EQ(p.seqs.size(), r.statistics().message_count);
    parts.push_back(p);
  }
  return parts;
}

// Every sample exactly once, in order across the parts.
void expect_each_sample_once(const std::vector<PartInfo>& parts) {
  std::vector<uint64_t> all;
  for (const PartInfo& p : parts) all.insert(all.end(), p.seqs.begin(), p.seqs.end());
  ASSERT_EQ(all.size(), static_cast<size_t>(kSamples));
  for (int i = 0; i < kSamples; ++i) EXPECT_EQ(all[i], static_cast<uint64_t>(i + 1));
}

struct SplitRun {
  std::string size_dir, duration_dir, setup_error;
};

SplitRun& split_run() {
  static SplitRun r;
  return r;
}

class RecorderFilesContract : public ::testing::Test {
 protected:
  // Two recorders of the same 30 pings (256 KiB, 25 ms apart): parts of 1 MiB, parts of 0.2 s.
  static void SetUpTestSuite() {
    SplitRun& run = split_run();
    testing::DomainLease domain;
    const std::string dir = testing::make_temp_dir("recorder_split");
    run.size_dir = dir + "/by_size";
    run.duration_dir = dir + "/by_duration";
    fs::create_directories(run.size_dir);
    fs::create_directories(run.duration_dir);
    dds::DdsOptions opts;
    opts.domain_id = domain.id();
    dds::Node node("contract_test", opts);
    testing::ServiceProcess by_size(AGDDS_BIN_AGDDS_RECORD, "recorder_split_size", domain.id(),
                                    {"-o", run.size_dir + "/run.mcap", "--include", "ag/bench/ping", "--split-size-mb",
                                     "1", "--chunk-size-mb", "0.3"});
    testing::ServiceProcess by_duration(AGDDS_BIN_AGDDS_RECORD, "recorder_split_duration", domain.id(),
                                        {"-o", run.duration_dir + "/run", "--include", "ag/bench/ping",
                                         "--split-duration-s", "0.2"});
    dds::Writer<msg::BenchSample> ping(node, dds::topics::bench_ping());
    for (auto* r : {&by_size, &by_duration})
      if (!testing::wait_for_log(r->child(), "matched 1 writer", Millis(20000))) {
        run.setup_error = r->service_name() + " did not match the test's writer; log:\n" + r->log_tail();
        return;
      }
    if (!ping.wait_for_readers(2, Millis(10000))) {
      run.setup_error = "the two recorders' readers did not match";
      return;
    }
    for (int i = 1; i <= kSamples; ++i) {
      if (!ping.write(sample(i))) run.setup_error = "write " + std::to_string(i) + " failed";
      std::this_thread::sleep_for(Millis(25));
    }
    ping.wait_for_acknowledgments(Millis(10000));
    std::this_thread::sleep_for(Millis(300));
    for (auto* r : {&by_size, &by_duration}) {
      r->child().signal(SIGINT);
      const auto rc = r->child().wait(Millis(15000));
      if (!rc || *rc != 0) run.setup_error = r->service_name() + " did not exit 0 on SIGINT; log:\n" + r->log_tail();
    }
  }

  // Every test but the full-disk one reads the split recordings.
  void SetUp() override {
    const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    if (name.find("FullDisk") == std::string::npos) {
      ASSERT_TRUE(split_run().setup_error.empty()) << split_run().setup_error;
    }
  }
};

TEST_F(RecorderFilesContract, SplitBySizeGivesCompletePartsHoldingEachSampleOnce) {
  const std::vector<std::string> files = mcap::recording_files({split_run().size_dir});
  ASSERT_GE(files.size(), 5u) << "7.5 MiB in parts of 1 MiB";
  for (size_t i = 0; i < files.size(); ++i) EXPECT_EQ(files[i], mcap::split_part_path(split_run().size_dir + "/run.mcap", i));
  const std::vector<PartInfo> parts = read_parts(files);
  expect_each_sample_once(parts);
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    // A part is closed before the message that arrives once it holds 1 MiB: at most one sample over.
    EXPECT_LE(parts[i].file_bytes, (1u << 20) + kPayloadBytes + 64 * 1024) << parts[i].path;
    EXPECT_GE(parts[i].file_bytes, 1u << 20) << parts[i].path;
    EXPECT_LE(parts[i].last_log_ns, parts[i + 1].first_log_ns);
  }
}

TEST_F(RecorderFilesContract, SplitByDurationGivesPartsOfAtMostTheDuration) {
  const std::vector<std::string> files = mcap::recording_files({split_run().duration_dir});
  ASSERT_GE(files.size(), 3u) << "about 0.75 s of pings in parts of 0.2 s";
  EXPECT_EQ(files.front(), split_run().duration_dir + "/run_0000.mcap") << "'.mcap' is added to an -o without it";
  const std::vector<PartInfo> parts = read_parts(files);
  expect_each_sample_once(parts);
  for (const PartInfo& p : parts) EXPECT_LT(p.last_log_ns - p.first_log_ns, 200'000'000u) << p.path;
}

// Where node and tests/node's packages exist: @mcap/core reads every part (indexed and CRC-validating stream reader).
// Both recordings are uncompressed: @mcap/core needs extra decompression packages for zstd/lz4.
TEST_F(RecorderFilesContract, SplitPartsAreReadByAnIndependentMcapReader) {
  std::string why_not;
  const fs::path module_dir = testing::node_modules_dir(&why_not);
  if (module_dir.empty()) GTEST_SKIP() << why_not;
  const std::string dir = testing::make_temp_dir("recorder_split_interop");
  const std::string script = dir + "/parts_check.js";
  std::ofstream(script) << R"js(
const path = require("path");
const fs = require("fs");
const { McapIndexedReader, McapStreamReader } = require(path.join(process.argv[2], "@mcap/core"));
async function check(file) {
  const buf = fs.readFileSync(file);
  const readable = { size: async () => BigInt(buf.length),
                     read: async (offset, size) => buf.subarray(Number(offset), Number(offset + size)) };
  const reader = await McapIndexedReader.Initialize({ readable });
  const topics = [];
  for (const ch of reader.channelsById.values()) {
    const schema = reader.schemasById.get(ch.schemaId);
    topics.push({ topic: ch.topic, schema: schema ? schema.name : "", encoding: ch.messageEncoding });
  }
  let indexed = 0;
  for await (const m of reader.readMessages()) indexed++;
  const stream = new McapStreamReader({ validateCrcs: true });
  stream.append(buf);
  let streamed = 0;
  for (let r; (r = stream.nextRecord()); ) if (r.type === "Message") streamed++;
  if (!stream.done()) throw new Error(file + ": stream reader did not reach the end");
  return { topics, indexed, streamed, statistics: Number(reader.statistics.messageCount) };
}
async function main() {
  const out = [];
  for (const f of process.argv.slice(3)) out.push(await check(f));
  console.log(JSON.stringify(out));
}
main().catch((e) => { console.error("parts_check: " + e.message); process.exit(1); });
)js";
  for (const std::string& d : {split_run().size_dir, split_run().duration_dir}) {
    const std::vector<std::string> files = mcap::recording_files({d});
    std::string cmd = "node '" + script + "' '" + module_dir.string() + "'";
    for (const std::string& f : files) cmd += " '" + f + "'";
    cmd += " > '" + dir + "/out.json' 2> '" + dir + "/err.txt'";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << "@mcap/core could not read the parts: " << testing::read_text(dir + "/err.txt");
    const nlohmann::json j = nlohmann::json::parse(testing::read_text(dir + "/out.json"));
    ASSERT_EQ(j.size(), files.size());
    uint64_t total = 0;
    for (size_t i = 0; i < files.size(); ++i) {
      const mcap::Reader ours(files[i]);
      const auto& p = j[i];
      ASSERT_EQ(p.at("topics").size(), 1u) << files[i];
      EXPECT_EQ(p.at("topics")[0].at("topic"), dds::topics::bench_ping().name);
      EXPECT_EQ(p.at("topics")[0].at("schema"), "agdds::msg::BenchSample");
      EXPECT_EQ(p.at("topics")[0].at("encoding"), "cdr");
      EXPECT_EQ(p.at("indexed").get<uint64_t>(), ours.statistics().message_count) << files[i];
      EXPECT_EQ(p.at("streamed").get<uint64_t>(), ours.statistics().message_count) << files[i];
      EXPECT_EQ(p.at("statistics").get<uint64_t>(), ours.statistics().message_count) << files[i];
      total += p.at("indexed").get<uint64_t>();
    }
    EXPECT_EQ(total, static_cast<uint64_t>(kSamples)) << d;
  }
}

TEST_F(RecorderFilesContract, PlayerReplaysTheDirectoryOfPartsAsOneRecording) {
  testing::DomainLease domain;
  dds::DdsOptions opts;
  opts.domain_id = domain.id();
  dds::Node node("contract_test", opts);
  dds::Reader<msg::BenchSample> reader(node, dds::topics::bench_ping(), nullptr, 256);
  testing::ServiceProcess player(AGDDS_BIN_AGDDS_PLAY, "player_parts", domain.id(),
                                 {split_run().size_dir, "--rate", "4", "--wait-readers-s", "10"});
  const auto rc = player.child().wait(Millis(30000));
  ASSERT_TRUE(rc && *rc == 0) << player.log_tail();
  std::vector<uint64_t> seqs;
  while (auto s = reader.take(Millis(seqs.size() < kSamples ? 3000 : 200))) seqs.push_back(s->seq());
  ASSERT_EQ(seqs.size(), static_cast<size_t>(kSamples)) << player.log_tail();
  for (int i = 0; i < kSamples; ++i) EXPECT_EQ(seqs[i], static_cast<uint64_t>(i + 1));
}

// A recorder in its own mount namespace writing onto a 3 MiB tmpfs. The namespace is gone with
// the shell, so the shell copies the file out next to the test's other files before it exits.
TEST_F(RecorderFilesContract, FullDiskStopsWithAClearErrorAndLeavesAReadableFile) {
  testing::DomainLease domain;
  const std::string dir = testing::make_temp_dir("recorder_full_disk");
  const std::string mnt = dir + "/tmpfs", out = dir + "/out";
  fs::create_directories(mnt);
  fs::create_directories(out);
  const std::string probe = "unshare -m --propagation private sh -c \"mount -t tmpfs -o size=1m agdds_probe '" + mnt +
                            "'\" > /dev/null 2>&1";
  if (std::system(probe.c_str()) != 0)
    GTEST_SKIP() << "unshare -m + mount tmpfs is not permitted here (needs root or CAP_SYS_ADMIN): no private tmpfs to fill";
  const std::string script = "mount -t tmpfs -o size=3m agdds_full_disk '" + mnt + "' || exit 97; '" +
                             AGDDS_BIN_AGDDS_RECORD + "' --domain " + std::to_string(domain.id()) + " -o '" + mnt +
                             "/full.mcap' --include ag/bench/ping --chunk-size-mb 0.25; rc=$?; cp '" + mnt +
                             "/full.mcap' '" + out + "/'; exit $rc";
  process::ChildSpec spec;
  spec.executable = "unshare";
  spec.args = {"-m", "--propagation", "private", "sh", "-c", script};
  spec.log_file = dir + "/recorder_full_disk.log";
  process::ChildProcess recorder(spec);

  dds::DdsOptions opts;
  opts.domain_id = domain.id();
  dds::Node node("contract_test", opts);
  dds::Writer<msg::BenchSample> ping(node, dds::topics::bench_ping());
  ASSERT_TRUE(testing::wait_for_log(recorder, "matched 1 writer", Millis(20000))) << recorder.log_tail();
  ASSERT_TRUE(ping.wait_for_readers(1, Millis(10000)));
  int sent = 0;
  for (int i = 1; i <= kSamples && recorder.running(); ++i) {
    ping.write(sample(i));
    ++sent;
    std::this_thread::sleep_for(Millis(25));
  }
  const auto rc = recorder.wait(Millis(15000));
  ASSERT_TRUE(rc.has_value()) << "the recorder did not stop on the full disk; log:\n" << recorder.log_tail();
  const std::string log = testing::read_text(recorder.log_file());
  ASSERT_NE(*rc, 97) << "mount failed: " << log;
  EXPECT_EQ(*rc, 1) << log;
  EXPECT_NE(log.find("No space left on device"), std::string::npos) << log;
  EXPECT_NE(log.find("stopped on a write error"), std::string::npos) << log;
  EXPECT_GT(sent, 12) << "more was sent than 3 MiB holds";

  const mcap::Reader r(out + "/full.mcap");
  EXPECT_FALSE(r.has_summary());
  EXPECT_LE(r.file_size(), 3u << 20);
  std::vector<uint64_t> seqs;
  r.for_each_message([&](const mcap::Message& m) { seqs.push_back(ping_seq(m)); });
  // 3 MiB hold 11 samples of 256 KiB with their records; the chunk being written when the disk
  // filled is lost, the ones before are complete.
  ASSERT_GE(seqs.size(), 8u) << r.recovery_note();
  EXPECT_LE(seqs.size(), 11u);
  for (size_t i = 0; i < seqs.size(); ++i) EXPECT_EQ(seqs[i], i + 1);
  EXPECT_EQ(r.verify_message_indexes(), seqs.size());
}

// The FIFO stands for a disk that stalls: the writer thread blocks in fwrite while DDS keeps
// delivering, so the queue (1 MiB) fills and later samples are dropped, not waited for.
TEST_F(RecorderFilesContract, FullWriteQueueDropsAndCountsSamplesAndTheFileStaysComplete) {
  testing::DomainLease domain;
  const std::string dir = testing::make_temp_dir("recorder_slow_disk");
  const std::string fifo = dir + "/slow.mcap";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << std::strerror(errno);
  const int fd = ::open(fifo.c_str(), O_RDONLY | O_NONBLOCK);  // so the recorder's open does not wait
  ASSERT_GE(fd, 0) << std::strerror(errno);
  testing::ServiceProcess rec(AGDDS_BIN_AGDDS_RECORD, "recorder_slow_disk", domain.id(),
                              {"-o", fifo, "--include", "ag/bench/ping", "--max-queue-mb", "1", "--chunk-size-mb",
                               "0.25", "--flush-interval-s", "0.1"});
  dds::DdsOptions opts;
  opts.domain_id = domain.id();
  dds::Node node("contract_test", opts);
  dds::Writer<msg::BenchSample> ping(node, dds::topics::bench_ping());
  ASSERT_TRUE(testing::wait_for_log(rec.child(), "matched 1 writer", Millis(20000))) << rec.log_tail();
  ASSERT_TRUE(ping.wait_for_readers(1, Millis(10000)));
  constexpr int kSent = 12;  // 3 MiB against a 1 MiB queue
  for (int i = 1; i <= kSent; ++i) {
    ASSERT_TRUE(ping.write(sample(i)));
    std::this_thread::sleep_for(Millis(25));
  }
  ping.wait_for_acknowledgments(Millis(5000));
  EXPECT_TRUE(testing::wait_for_log(rec.child(), "write queue full", Millis(5000))) << rec.log_tail();

  std::string bytes;
  std::thread drain([&] {
    ::fcntl(fd, F_SETFL, 0);  // blocking reads until the recorder closes the file
    char buf[1 << 16];
    for (ssize_t n; (n = ::read(fd, buf, sizeof(buf))) != 0;)
      if (n > 0) bytes.append(buf, static_cast<size_t>(n));
      else if (errno != EINTR) break;
  });
  std::this_thread::sleep_for(Millis(300));
  rec.child().signal(SIGINT);
  const auto rc = rec.child().wait(Millis(15000));
  drain.join();
  ::close(fd);
  ASSERT_TRUE(rc && *rc == 0) << rec.log_tail();
  const std::string log = testing::read_text(rec.child().log_file());
  const size_t at = log.find(" samples were DROPPED");
  ASSERT_NE(at, std::string::npos) << log;
  const size_t start = log.rfind(' ', at - 1) + 1;
  const int dropped = std::stoi(log.substr(start, at - start));

  const std::string copy = dir + "/slow_copy.mcap";
  std::ofstream(copy, std::ios::binary) << bytes;
  const mcap::Reader r(copy);
  EXPECT_TRUE(r.has_summary()) << r.recovery_note();
  std::vector<uint64_t> seqs;
  r.for_each_message([&](const mcap::Message& m) { seqs.push_back(ping_seq(m)); });
  EXPECT_GE(dropped, 1);
  EXPECT_GE(seqs.size(), 3u) << "about 1 MiB of samples fit in the queue";
  EXPECT_EQ(static_cast<int>(seqs.size()) + dropped, kSent) << log;
  EXPECT_EQ(seqs.front(), 1u);
  for (size_t i = 1; i < seqs.size(); ++i) EXPECT_LT(seqs[i - 1], seqs[i]);
  EXPECT_EQ(r.verify_message_indexes(), seqs.size());
}

}  // namespace
}  // namespace agdds
