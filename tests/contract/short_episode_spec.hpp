#pragma once
// The launch spec of a short episode across the four services (small camera, 60 mapping steps,
// few candidates and grasps): what the contract tests that run whole episodes through
// agdds_launch share. `episodes` runs of the packed 4-object scene, seed 3 on.
#include <string>

namespace agdds::testing {

inline std::string short_episode_spec(const std::string& name, int episodes) {
  return R"(
name: )" + name + R"(
services:
  - name: arm_sim
    executable: arm_sim_service
    args: ["--width", "160", "--height", "120"]
  - name: mapping
    executable: mapping_service
    args: ["--steps-per-view", "60", "--downsample", "1"]
  - name: inference
    executable: inference_service
  - name: view_selection
    executable: view_selection_service
job:
  executable: orchestrator
  args: ["--scene", "packed", "--seed", "3", "--objects", "4", "--episodes", ")" +
         std::to_string(episodes) + R"(", "--method", "activegrasp",
         "--candidates", "24", "--ig-grasps", "32", "--ig-steps", "10", "--ig-fit-steps", "5",
         "--exec-grasps", "64", "--exec-steps", "20", "--exec-fit-steps", "5", "--execute-top", "16",
         "--out", "${RUN_DIR}/episodes", "--results", "${RUN_DIR}/episodes.jsonl"]
)";
}

}  // namespace agdds::testing
