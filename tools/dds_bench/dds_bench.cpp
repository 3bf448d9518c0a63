// dds_bench: one-way latency, throughput and loss of large samples between two processes.
//
//   dds_bench run  [--sizes-mb 0.1,1,2,4] [--rate-hz 10 | 0 = closed loop] [--count 200] [--delivery auto|shm]
//                  [--readers N]
//                  [--responder-elsewhere]
//   dds_bench echo                       (the responder; `run` starts it as a child process, unless
//                                         --responder-elsewhere: one started on another host)
//
// --readers N: both writers (ping, echo) wait until N readers have matched before their first
// sample, so a further reader started before the benchmark (agdds_record, N = 2) is sure to be
// matched and must receive every sample from the first: DDS hands a volatile writer's samples
// only to readers matched when it writes.
//
// The responder stamps CLOCK_MONOTONIC when it takes each sample and echoes the stamps back on a
// small topic, so latency is one-way (writer -> reader), measured on one host's clock.

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <map>
#include <sstream>

#include "agdds/dds/cli.hpp"
#include "agdds/dds/io.hpp"
#include "agdds/dds/service_runtime.hpp"
#include "agdds/dds/shutdown.hpp"
#include "agdds/dds/time.hpp"
#include "agdds/process/child_process.hpp"

// Inside namespace agdds so that `dds::` means agdds::dds (Fast DDS declares a global ::dds).
namespace agdds {
using dds::Millis;

namespace {

// "shm": data-sharing off, so samples go through the SHM transport (what crosses processes when
// a type is unbounded); "auto": the profile's data-sharing (the default for bounded types).
void apply_delivery(const std::string& delivery, eprosima::fastdds::dds::DataSharingQosPolicy& ds) {
  if (delivery == "shm") ds.off();
}

int run_echo(const dds::DdsOptions& options, const std::string& delivery, const std::string& name, int readers) {
  dds::ServiceRuntime runtime(name, options);
  dds::Writer<msg::BenchEcho> echo(runtime.node(), dds::topics::bench_echo());
  // The ping reader comes after the echo writer has its readers, so the run's first ping (which
  // waits for this reader) cannot be echoed before every echo reader is matched.
  if (readers > 1 && !echo.wait_for_readers(readers, Millis(20000)))
    spdlog::warn("dds_bench echo: only {} of {} echo readers matched within 20 s", echo.matched_readers(), readers);
  dds::Reader<msg::BenchSample> ping(
      runtime.node(), dds::topics::bench_ping(),
      [&](const msg::BenchSample& s) {
        msg::BenchEcho e;
        e.seq(s.seq());
        e.send_time_ns(s.send_time_ns());
        e.receive_time_ns(dds::monotonic_ns());
        e.payload_bytes(static_cast<uint32_t>(s.payload().size()));
        echo.write(e);
      },
      0, [&](auto& q) { apply_delivery(delivery, q.data_sharing()); });
  return runtime.run();
}

struct Row {
  double size_mb = 0;
  uint64_t sent = 0, received = 0, write_failures = 0, retried = 0;
  double p50_ms = 0, p99_ms = 0, max_ms = 0, mb_per_s = 0;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double idx = p * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(idx)), hi = static_cast<size_t>(std::ceil(idx));
  return v[lo] + (v[hi] - v[lo]) * (idx - lo);
}

int run_bench(const dds::DdsOptions& options, const std::vector<double>& sizes_mb, double rate_hz, int count,
              const std::string& delivery, int readers, const std::string& self, bool responder_elsewhere,
              int write_retries) {
  const int domain = dds::resolve_domain_id(options);
  std::vector<std::string> args{"echo", "--domain", std::to_string(domain), "--delivery", delivery,
                                "--readers", std::to_string(readers), "--log-level", "warn"};
  if (!options.profile_file.empty()) args.insert(args.end(), {"--dds-profile", options.profile_file});
  std::optional<process::ChildProcess> responder;
  process::ChildSpec responder_spec{self, args, {}, ""};
  responder_spec.die_with_parent = true;  // a killed run must not leave its responder behind
  if (!responder_elsewhere) responder.emplace(responder_spec);

  dds::Node node("dds_bench", options);
  dds::Writer<msg::BenchSample> ping(node, dds::topics::bench_ping(),
                                     [&](auto& q) { apply_delivery(delivery, q.data_sharing()); });
  dds::Reader<msg::BenchEcho> echo(node, dds::topics::bench_echo(), nullptr, 1 << 16);
  if (!ping.wait_for_readers(1, Millis(10000)) || !echo.wait_for_writers(1, Millis(10000))) {
    std::fprintf(stderr, "dds_bench: the responder did not match within 10 s\n");
    return 1;
  }
  if (readers > 1 && !ping.wait_for_readers(readers, Millis(30000))) {
    std::fprintf(stderr, "dds_bench: only %d of %d ping readers matched within 30 s\n", ping.matched_readers(), readers);
    return 1;
  }
  std::this_thread::sleep_for(Millis(300));  // let discovery settle both ways

  std::vector<Row> rows;
  for (double size_mb : sizes_mb) {
    Row row;
    row.size_mb = size_mb;
    const size_t bytes = static_cast<size_t>(size_mb * 1024 * 1024);
    msg::BenchSample sample;
    sample.payload().resize(std::min<size_t>(bytes, MAX_BENCH_BYTES));
    for (size_t i = 0; i < sample.payload().size(); ++i) sample.payload()[i] = static_cast<uint8_t>(i * 131);
    echo.clear();
    const auto period = std::chrono::nanoseconds(rate_hz > 0 ? static_cast<int64_t>(1e9 / rate_hz) : 0);
    auto next = std::chrono::steady_clock::now();
    const int64_t t0 = dds::monotonic_ns();
    static uint64_t seq = 0;
    const uint64_t first_seq = seq + 1;
    for (int i = 0; i < count; ++i) {
      sample.seq(++seq);
      sample.send_time_ns(dds::monotonic_ns());
      bool written = ping.write(sample);
      // A refused write ("Full WriterCache": a slow reader still holds the history's slots) is
      // tried again after the reader had time to catch up, when --write-retries asks for it.
      for (int r = 0; !written && r < write_retries; ++r) {
        std::this_thread::sleep_for(Millis(20));
        ++row.retried;
        written = ping.write(sample);
      }
      if (written) ++row.sent; else ++row.write_failures;
      if (rate_hz > 0) {
        next += period;
        std::this_thread::sleep_until(next);
      } else {
        // Closed loop: the next sample goes once this one is acknowledged, which measures the
        // sustained reliable throughput instead of how fast a queue overflows.
        ping.wait_for_acknowledgments(Millis(2000));
      }
    }
    ping.wait_for_acknowledgments(Millis(5000));
    std::vector<double> lat_ms;
    int64_t last_rx = t0;
    while (auto e = echo.take(Millis(1000))) {
      if (e->seq() < first_seq || e->payload_bytes() != sample.payload().size()) continue;
      lat_ms.push_back(1e-6 * static_cast<double>(e->receive_time_ns() - e->send_time_ns()));
      last_rx = std::max(last_rx, e->receive_time_ns());
      if (lat_ms.size() == row.sent) break;
    }
    row.received = lat_ms.size();
    row.p50_ms = percentile(lat_ms, 0.5);
    row.p99_ms = percentile(lat_ms, 0.99);
    row.max_ms = lat_ms.empty() ? NAN : *std::max_element(lat_ms.begin(), lat_ms.end());
    const double secs = 1e-9 * static_cast<double>(last_rx - t0);
    row.mb_per_s = secs > 0 ? row.received * (sample.payload().size() / 1048576.0) / secs : 0;
    rows.push_back(row);
    std::fprintf(stderr, "dds_bench: %.2f MB done (%lu/%lu received, %lu retried writes)\n", size_mb,
                 (unsigned long)row.received, (unsigned long)row.sent, (unsigned long)row.retried);
  }

  std::printf("\n| size (MB) | rate (Hz) | delivery | sent | received | lost | p50 (ms) | p99 (ms) | max (ms) | MB/s |\n");
  std::printf("|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|\n");
  bool all_delivered = true;
  for (const Row& r : rows) {
    const uint64_t lost = r.sent + r.write_failures - r.received;
    all_delivered = all_delivered && lost == 0;
    std::printf("| %.1f | %s | %s | %lu | %lu | %lu | %.3f | %.3f | %.3f | %.1f |\n", r.size_mb,
                rate_hz > 0 ? std::to_string(static_cast<int>(rate_hz)).c_str() : "max",
                delivery == "shm" ? "SHM transport" : "data-sharing", (unsigned long)r.sent,
                (unsigned long)r.received, (unsigned long)lost, r.p50_ms, r.p99_ms, r.max_ms, r.mb_per_s);
  }
  if (responder) responder->stop();
  return all_delivered ? 0 : 2;
}

std::vector<double> parse_sizes(const std::string& s) {
  std::vector<double> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const double v = std::stod(item);
    if (!(v > 0 && v <= 4.0)) throw std::invalid_argument("sizes must be in (0, 4] MB, got " + item);
    out.push_back(v);
  }
  return out;
}

}  // namespace

int dds_bench_main(int argc, char** argv) {
  dds::install_shutdown_signals();
  agdds::cli::App app{"DDS latency/throughput benchmark between two processes"};
  app.require_subcommand(1);
  dds::DdsOptions options;
  dds::add_dds_cli_options(app, options);
  std::string delivery = "auto";
  app.add_option("--delivery", delivery, "auto: profile's data-sharing; shm: SHM transport only")
      ->check(agdds::cli::IsMember({"auto", "shm"}));
  int readers = 1;
  app.add_option("--readers", readers,
                 "each writer waits for this many matched readers before its first sample (2: a recorder started "
                 "first hears every sample)")
      ->check(agdds::cli::Range(1, 16));
  auto* echo_cmd = app.add_subcommand("echo", "the responder process");
  // One instance per service name and domain: a second responder on the same domain needs its own name.
  std::string echo_name = "dds_bench_echo";
  echo_cmd->add_option("--name", echo_name, "service name of the responder (a second one on the domain needs another)");
  auto* run_cmd = app.add_subcommand("run", "start a responder and measure");
  std::string sizes = "0.1,1,2,4";
  double rate_hz = 10;
  int count = 200;
  run_cmd->add_option("--sizes-mb", sizes, "comma-separated payload sizes in MiB (<= 4)");
  run_cmd->add_option("--rate-hz", rate_hz, "publish rate; 0 = closed loop (each sample waits for the previous one's acknowledgment)");
  run_cmd->add_option("--count", count, "samples per size")->check(agdds::cli::PositiveNumber);
  int write_retries = 0;
  run_cmd->add_option("--write-retries", write_retries,
                      "try a refused write again up to this many times, 20 ms apart (0: a refused write is lost)")
      ->check(agdds::cli::Range(0, 1000));
  bool responder_elsewhere = false;
  run_cmd->add_flag("--responder-elsewhere", responder_elsewhere,
                    "do not start a responder: measure against a `dds_bench echo` started elsewhere (another host)");
  echo_cmd->fallthrough();
  run_cmd->fallthrough();
  AGDDS_CLI_PARSE(app, argc, argv);
  dds::setup_logging(echo_cmd->parsed() ? "dds_bench_echo" : "dds_bench", options.log_level);
  try {
    if (echo_cmd->parsed()) return run_echo(options, delivery, echo_name, readers);
    const std::string self = std::filesystem::canonical("/proc/self/exe").string();
    return run_bench(options, parse_sizes(sizes), rate_hz, count, delivery, readers, self, responder_elsewhere,
                     write_retries);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dds_bench: %s\n", e.what());
    return 1;
  }
}
}  // namespace agdds

int main(int argc, char** argv) { return agdds::dds_bench_main(argc, argv); }
