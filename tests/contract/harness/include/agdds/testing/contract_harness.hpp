#pragma once
// Contract-test harness: run a service binary as a child process on a domain of its own, drive it
// over DDS from the test process, and always reap it and check its shared memory is released.

#include <chrono>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "agdds/dds/io.hpp"
#include "agdds/dds/node.hpp"
#include "agdds/process/child_process.hpp"

namespace agdds::testing {

/// A DDS domain id no other running test holds (an flock'd file per id in /tmp/agdds-domains),
/// released when the object dies. Ids are taken from 1..230 but 200; 0 is left to interactive use,
/// 200 to the benchmark (tools/benchmark/run-benchmark.sh's default), 231 to test_dds.
class DomainLease {
 public:
  DomainLease();
  ~DomainLease();
  DomainLease(const DomainLease&) = delete;
  DomainLease& operator=(const DomainLease&) = delete;
  int id() const { return id_; }

 private:
  int id_ = -1;
  int fd_ = -1;
};

/// Names of the entries in /dev/shm (Fast DDS segments, port queues, data-sharing pools).
std::set<std::string> shm_entries();

/// The pid agdds_launch last reported for `service` in its log ("READY" or "restarted" lines);
/// -1 when none.
int launched_pid(const std::string& launcher_log, const std::string& service);

/// Entries of `after` that are not in `before` and that no live process maps (a segment, or its
/// "_el" / "_mutex" lock, of another process running beside the test is not a leftover).
std::vector<std::string> new_entries(const std::set<std::string>& before, const std::set<std::string>& after);

/// A service binary running as its own process on `domain`, with its log in the test's temp dir.
class ServiceProcess {
 public:
  ServiceProcess(const std::string& executable, const std::string& service_name, int domain,
                 std::vector<std::string> extra_args = {}, std::map<std::string, std::string> env = {});
  ~ServiceProcess();

  /// Waits until the service publishes READY (from this process's pid) on the status topic.
  /// Returns the READY status, or nullopt with the log tail in `why`.
  std::optional<msg::ServiceStatus> wait_ready(dds::Reader<msg::ServiceStatus>& status, dds::Millis timeout,
                                               std::string* why = nullptr);
  /// SIGTERM and wait; returns the exit code (128 + signal when it had to be killed).
  int stop(dds::Millis grace = dds::Millis(10000));
  process::ChildProcess& child() { return *child_; }
  const std::string& service_name() const { return service_name_; }
  std::string log_tail() const { return child_->log_tail(); }

 private:
  std::string service_name_;
  std::unique_ptr<process::ChildProcess> child_;
};

/// A fresh temporary directory for a test's files (kept for inspection under /tmp).
std::string make_temp_dir(const std::string& prefix);

/// agdds_launch (the binary at `agdds_launch`; the services are taken from its folder) on
/// `spec_text`, written to <run_dir>/spec.yaml, with --run-dir run_dir and --domain `domain`, then
/// `launcher_args`, then `--` and `job_args` when there are any. Its output goes to
/// <run_dir>/launch.log; it dies with the test process (so do its services, with it).
std::unique_ptr<process::ChildProcess> start_launcher(const std::string& agdds_launch, const std::string& spec_text,
                                                      const std::string& run_dir, int domain,
                                                      const std::vector<std::string>& launcher_args = {},
                                                      const std::vector<std::string>& job_args = {});

/// The whole content of a text file ("" when it cannot be read).
std::string read_text(const std::string& path);

/// The node_modules folder of tests/node (the npm packages tests read our files with, as other
/// tools would: @mcap/core, Foxglove's schemas; installed by tools/install-deps.sh), or "" with
/// `why_not` saying why it cannot be used (no node, packages not installed).
std::string node_modules_dir(std::string* why_not);

/// Polls the child's log file until it contains `text` (e.g. the recorder's "<topic> matched 1
/// writer(s)"); false after `timeout`.
bool wait_for_log(const process::ChildProcess& child, const std::string& text, dds::Millis timeout);

}  // namespace agdds::testing
