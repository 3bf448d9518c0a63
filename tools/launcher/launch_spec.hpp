#pragma once
// A launch spec: which service processes to start, with which arguments, and the job to run once
// they are all READY. Read from YAML (deploy/launch/*.yaml):
//
//   name: episode
//   services:
//     - name: arm_sim                 # the service name it publishes in its status
//       executable: arm_sim_service   # relative names are looked up in --bin-dir
//       args: ["--config", "deploy/config/arm_sim.yaml"]
//       ready_timeout_s: 30
//       restart: on-failure           # never (default) | on-failure: restart it when it dies
//       max_restarts: 3               # then the launcher stops the job and exits non-zero
//       restart_delay_s: 1            # back-off before a restart, doubled each time
//       identity: arm_sim             # with --security-dir: whose certificate (default: name)
//   job:
//     executable: orchestrator
//     args: ["--episodes", "1"]
//     identity: orchestrator          # (the job's default)
//
// A key other than these is an error naming it, where it is and the closest known key, so a
// misspelling (`ready_timout_s`) never launches with the default instead.

#include <string>
#include <vector>

namespace agdds::launch {

struct ProcessSpec {
  std::string name;
  std::string executable;
  std::vector<std::string> args;
  double ready_timeout_s = 30.0;
  /// What the launcher does when the service exits with a non-zero code (a crash, a kill) while
  /// the job runs, like ROS 2 launch's respawn: nothing and stop the job (kNever), or restart it
  /// up to max_restarts times, waiting restart_delay_s, doubled each time, before each. A clean
  /// exit (code 0, e.g. a SHUTDOWN command) is never restarted. Services only.
  enum class Restart { kNever, kOnFailure };
  Restart restart = Restart::kNever;
  int max_restarts = 3;
  double restart_delay_s = 1.0;
  /// Under agdds_launch --security-dir DIR: the process runs with DIR/<identity>/profile.xml
  /// (deploy/security/make-security.sh makes one per identity). Default: the service's name; for
  /// the job "orchestrator".
  std::string identity;
};

struct LaunchSpec {
  std::string name;
  std::vector<ProcessSpec> services;
  bool has_job = false;
  ProcessSpec job;
};

/// Parses a spec; throws std::runtime_error naming the file and the problem.
LaunchSpec load_launch_spec(const std::string& path);

/// Expands "${VAR}" in an argument from `vars` (e.g. RUN_DIR, SOURCE_DIR); unknown names throw.
std::string expand(const std::string& arg, const std::vector<std::pair<std::string, std::string>>& vars);

}  // namespace agdds::launch
