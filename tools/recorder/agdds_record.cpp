// agdds_record: records the project's topics into an MCAP file without compiling against their
// types (the serialized CDR is stored as received, "cdr" encoding, IDL text as "omgidl" schema).
//
//   agdds_record [-o run.mcap] [--include 'camera/*'] [--exclude 'bench/*'] [--compression zstd]
//                [--split-size-mb 1024] [--split-duration-s 600]
//
// Without -o the file is ./recording_<YYYYmmdd_HHMMSS>.mcap (local time) in the current folder.
// With a split limit the recording is a series of complete files run_0000.mcap, run_0001.mcap, ...
// next to run.mcap (agdds_mcap_info and agdds_play take them, or their directory, as one recording).
// A second recorder with the same -o refuses (exit 1; an flock on <output>.lock) instead of
// corrupting the first one's file. SIGINT/SIGTERM close the file with its summary. Each chunk is written out when full or after
// --flush-interval-s, so a killed recorder leaves a file readable up to its last complete chunk.

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>

#include <spdlog/spdlog.h>

#include "agdds/dds/cli.hpp"
#include "agdds/dds/node.hpp"
#include "agdds/dds/shutdown.hpp"
#include "output_lock.hpp"
#include "topic_filter.hpp"
#include "topic_recorder.hpp"

// Inside namespace agdds so that `dds::` means agdds::dds (Fast DDS declares a global ::dds).
namespace agdds {
namespace {

std::string default_output() {
  char buf[64];
  const std::time_t t = std::time(nullptr);
  std::strftime(buf, sizeof(buf), "recording_%Y%m%d_%H%M%S.mcap", std::localtime(&t));
  return buf;
}

// CPU time and peak memory of this process, for the benchmark figures in docs/recording.md.
void log_resource_use() {
  rusage u{};
  if (::getrusage(RUSAGE_SELF, &u) != 0) return;
  const double user_s = static_cast<double>(u.ru_utime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec);
  const double sys_s = static_cast<double>(u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_stime.tv_usec);
  spdlog::info("recorder: resource use: cpu user {:.3f} s, sys {:.3f} s, peak RSS {:.1f} MiB", user_s, sys_s,
               static_cast<double>(u.ru_maxrss) / 1024.0);
}

int run(int argc, char** argv) {
  dds::install_shutdown_signals();
  agdds::cli::App app("Record DDS topics of the catalogue into an MCAP file");
  dds::DdsOptions dds_options;
  dds::add_dds_cli_options(app, dds_options);
  recorder::RecorderOptions options;
  options.output_path = default_output();
  std::vector<std::string> include, exclude;
  std::string compression = "none";
  double chunk_mb = 4.0, flush_interval_s = 1.0, split_mb = 0.0, split_s = 0.0, queue_mb = 512.0;
  bool list = false;
  app.add_option("-o,--output", options.output_path,
                 "MCAP file to write (replaced if it exists and no other recorder holds it); default: "
                 "./recording_<YYYYmmdd_HHMMSS>.mcap in the current folder, local time");
  app.add_option("--include", include, "glob of topics to record (repeatable; default: all)");
  app.add_option("--exclude", exclude, "glob of topics not to record (repeatable)");
  app.add_option("--compression", compression, "chunk compression")->check(agdds::cli::IsMember({"none", "zstd", "lz4"}));
  app.add_option("--chunk-size-mb", chunk_mb, "close a chunk once it holds this much")->check(agdds::cli::Range(0.01, 1024.0));
  app.add_option("--flush-interval-s", flush_interval_s, "write a chunk out at least this often")->check(agdds::cli::Range(0.01, 3600.0));
  app.add_option("--split-size-mb", split_mb, "start a new file once one holds this much (0: never)")
      ->check(agdds::cli::Range(0.0, 1048576.0));
  app.add_option("--split-duration-s", split_s, "start a new file once one spans this long (0: never)")
      ->check(agdds::cli::Range(0.0, 1e7));
  app.add_option("--max-queue-mb", queue_mb, "samples waiting to be written may hold this much; more are dropped")
      ->check(agdds::cli::Range(1.0, 65536.0));
  app.add_flag("--list", list, "print the topics that would be recorded and exit");
  AGDDS_CLI_PARSE(app, argc, argv);
  dds::setup_logging("agdds_record", dds_options.log_level);
  options.compression = mcap::parse_compression(compression);
  options.chunk_size_bytes = static_cast<uint64_t>(chunk_mb * 1048576.0);
  options.split_size_bytes = static_cast<uint64_t>(split_mb * 1048576.0);
  options.split_duration_ns = static_cast<uint64_t>(split_s * 1e9);
  options.max_queue_bytes = static_cast<uint64_t>(queue_mb * 1048576.0);
  if (split_mb > 0 && split_mb < 0.1) {
    std::fprintf(stderr, "agdds_record: --split-size-mb %g is below the smallest part, 0.1 MB\n", split_mb);
    return 2;
  }

  std::vector<dds::TopicInfo> topics;
  for (const dds::TopicInfo& t : dds::topics::all())
    if (recorder::topic_selected(t.name, include, exclude)) topics.push_back(t);
  if (list) {
    for (const auto& t : topics) std::printf("%s\t%s\t%s\n", t.name.c_str(), t.type_name.c_str(), t.qos.c_str());
    return 0;
  }
  if (topics.empty()) {
    std::fprintf(stderr, "agdds_record: no catalogue topic matches the include/exclude patterns\n");
    return 2;
  }

  // Before anything opens the file: a second recorder on the same -o refuses here (exit 1) and the
  // first one's file stays whole. Held until run() returns, after the file is closed.
  std::unique_ptr<recorder::OutputLock> lock;
  try {
    lock = std::make_unique<recorder::OutputLock>(options.output_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agdds_record: %s\n", e.what());
    return 1;
  }
  dds::Node node("agdds_record", dds_options);
  recorder::TopicRecorder rec(node, topics, options);
  spdlog::info("recorder: recording {} topics on domain {} into {} ({})", topics.size(), node.domain_id(),
               rec.files().front(), compression);
  const auto flush_age = std::chrono::milliseconds(static_cast<int64_t>(flush_interval_s * 1000));
  while (!dds::wait_for_shutdown(std::chrono::milliseconds(50))) {
    rec.flush_if_older_than(flush_age);
    if (!rec.error().empty()) break;
  }
  const std::string error = rec.error();
  std::string close_error;
  try {
    rec.stop();
  } catch (const std::exception& e) {
    close_error = e.what();
  }
  log_resource_use();
  spdlog::info("recorder: write queue peak {:.1f} MiB, longest write of one sample {:.1f} ms",
               static_cast<double>(rec.peak_queue_bytes()) / 1048576.0, rec.max_write_ms());
  if (rec.lost() > 0)
    spdlog::warn("recorder: {} samples were LOST before they reached the recorder (DDS sample-lost status: the "
                 "writers' histories moved on while the recorder fell behind)", rec.lost());
  if (rec.dropped() > 0)
    spdlog::warn("recorder: {} samples were DROPPED because the write queue was full (--max-queue-mb)", rec.dropped());
  const std::vector<std::string> files = rec.files();
  if (!error.empty() || !close_error.empty()) {
    if (!close_error.empty() && close_error != error) spdlog::error("{}", close_error);
    spdlog::error("recorder: stopped on a write error ({}); {} holds the data up to its last complete chunk "
                  "({} messages were taken before it)", error.empty() ? close_error : error, files.back(), rec.messages());
    return 1;
  }
  spdlog::info("recorder: closed {}{}: {} messages, {} bytes", files.back(),
               files.size() > 1 ? " (last of " + std::to_string(files.size()) + " parts)" : std::string(), rec.messages(),
               rec.file_bytes());
  return 0;
}

}  // namespace
}  // namespace agdds

int main(int argc, char** argv) {
  try {
    return agdds::run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "agdds_record: %s\n", e.what());
    return 1;
  }
}
