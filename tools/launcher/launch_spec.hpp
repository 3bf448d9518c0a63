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
//   job:
//     executable: orchestrator
//     args: ["--episodes", "1"]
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
