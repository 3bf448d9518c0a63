// agdds_record: records the project's topics into an MCAP file without compiling against their
// types (the serialized CDR is stored as received, "cdr" encoding, IDL text as "omgidl" schema).
//
//   agdds_record -o run.mcap [--include 'camera/*'] [--exclude 'bench/*'] [--compression zstd]
//
// SIGINT/SIGTERM close the file with its summary. Each chunk is written out when full or after
// --flush-interval-s, so a killed recorder leaves a file readable up to its last complete chunk.

#include <chrono>
#include <cstdio>
#include <ctime>

#include <spdlog/spdlog.h>

#include "agdds/dds/cli.hpp"
#include "agdds/dds/node.hpp"
#include "agdds/dds/shutdown.hpp"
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

int run(int argc, char** argv) {
  dds::install_shutdown_signals();
  CLI::App app("Record DDS topics of the catalogue into an MCAP file");
  dds::DdsOptions dds_options;
  dds::add_dds_cli_options(app, dds_options);
  recorder::RecorderOptions options;
  options.output_path = default_output();
  std::vector<std::string> include, exclude;
  std::string compression = "none";
  double chunk_mb = 4.0, flush_interval_s = 1.0;
  bool list = false;
  app.add_option("-o,--output", options.output_path, "MCAP file to write (replaced if it exists)");
  app.add_option("--include", include, "glob of topics to record (repeatable; default: all)");
  app.add_option("--exclude", exclude, "glob of topics not to record (repeatable)");
  app.add_option("--compression", compression, "chunk compression")->check(CLI::IsMember({"none", "zstd", "lz4"}));
  app.add_option("--chunk-size-mb", chunk_mb, "close a chunk once it holds this much")->check(CLI::Range(0.01, 1024.0));
  app.add_option("--flush-interval-s", flush_interval_s, "write a chunk out at least this often")->check(CLI::Range(0.01, 3600.0));
  app.add_flag("--list", list, "print the topics that would be recorded and exit");
  CLI11_PARSE(app, argc, argv);
  dds::setup_logging("agdds_record", dds_options.log_level);
  options.compression = mcap::parse_compression(compression);
  options.chunk_size_bytes = static_cast<uint64_t>(chunk_mb * 1048576.0);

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

  dds::Node node("agdds_record", dds_options);
  recorder::TopicRecorder rec(node, topics, options);
  spdlog::info("recorder: recording {} topics on domain {} into {} ({})", topics.size(), node.domain_id(),
               options.output_path, compression);
  const auto flush_age = std::chrono::milliseconds(static_cast<int64_t>(flush_interval_s * 1000));
  while (!dds::wait_for_shutdown(std::chrono::milliseconds(50))) {
    rec.flush_if_older_than(flush_age);
    if (!rec.error().empty()) break;
  }
  const std::string error = rec.error();
  try {
    rec.stop();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  if (!error.empty()) {
    spdlog::error("recorder: stopped on a write error; {} holds the data up to it", options.output_path);
    return 1;
  }
  spdlog::info("recorder: closed {}: {} messages, {} bytes", options.output_path, rec.messages(), rec.file_bytes());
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
