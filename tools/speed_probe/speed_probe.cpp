// agdds_speed_probe: times a fixed compute workload (dense 3x3-block products and square roots,
// the arithmetic our rasteriser and trainers do) on one thread and on two at once, and prints
//   machine: <CPU model>, <N> cores | speed 1.02x (0.412 s per run; reference 0.420 s) | 2 threads 1.96x
// "speed" is the reference time over this machine's single-thread time (the best of --runs), so
// 1.00x is the project's 2-core VM on a quiet day and 0.5x a machine (or a moment) half as fast;
// "2 threads" is how many runs two threads finish in the time of one: about 2 when both cores are
// free, about 1 when another job holds one. Figures measured beside this line can be compared
// across machines and days through it. --json prints the same as one JSON object.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "agdds/cli/cli.hpp"
#include <Eigen/Dense>

namespace {

// Single-thread time of one run on the project machine (2-core AMD EPYC VM), quiet, Release:
// 0.298-0.306 s in three runs on 2026-12-20.
constexpr double kReferenceSeconds = 0.30;

double workload() {
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity() * 0.999;
  const Eigen::Matrix3d b = (Eigen::Matrix3d() << 0.9, 0.01, 0.0, -0.01, 0.9, 0.02, 0.0, -0.02, 0.9).finished();
  double s = 0;
  for (int i = 0; i < 60'000'000; ++i) {
    a = a * b + Eigen::Matrix3d::Identity() * 0.1;
    s += std::sqrt(static_cast<double>(i) + a(0, 0));
  }
  return s;
}

double seconds_of(int threads) {
  std::vector<std::thread> pool;
  std::vector<double> sink(static_cast<size_t>(threads));
  const auto t0 = std::chrono::steady_clock::now();
  for (int t = 0; t < threads; ++t) pool.emplace_back([&sink, t] { sink[static_cast<size_t>(t)] = workload(); });
  for (auto& th : pool) th.join();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  volatile double keep = sink[0];  // the result is used: the loop cannot be dropped
  (void)keep;
  return s;
}

std::string cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(colon + 2);
    }
  return "unknown CPU";
}

}  // namespace

int main(int argc, char** argv) {
  agdds::cli::App app{"Machine-speed probe for the figures in docs/"};
  int runs = 3;
  bool json = false;
  app.add_option("--runs", runs, "runs per thread count (the best one counts)")->check(agdds::cli::PositiveNumber);
  app.add_flag("--json", json, "print one JSON object instead of the line");
  AGDDS_CLI_PARSE(app, argc, argv);

  double one = 1e9, two = 1e9;
  for (int r = 0; r < runs; ++r) {
    one = std::min(one, seconds_of(1));
    two = std::min(two, seconds_of(2));
  }
  const double speed = kReferenceSeconds / one, parallel = 2.0 * one / two;
  const unsigned cores = std::thread::hardware_concurrency();
  if (json)
    std::printf("{\"cpu\": \"%s\", \"cores\": %u, \"speed\": %.3f, \"single_thread_s\": %.4f, \"reference_s\": %.4f, "
                "\"two_thread_speedup\": %.3f}\n",
                cpu_model().c_str(), cores, speed, one, kReferenceSeconds, parallel);
  else
    std::printf("machine: %s, %u cores | speed %.2fx (%.3f s per run; reference %.3f s) | 2 threads %.2fx\n",
                cpu_model().c_str(), cores, speed, one, kReferenceSeconds, parallel);
  return 0;
}
