# The benchmark's system (tools/benchmark/run-benchmark.sh): the services of the main episode at
# the reference settings; the episodes, policies and settings come after -- on the command line.
name: benchmark
services:
  - name: arm_sim
    executable: arm_sim_service
    args: ["--width", "320", "--height", "240"]
    ready_timeout_s: 30
  - name: mapping
    executable: mapping_service
    args: ["--steps-per-view", "1000"]
    ready_timeout_s: 30
  - name: inference
    executable: inference_service
    ready_timeout_s: 30
  - name: view_selection
    executable: view_selection_service
    ready_timeout_s: 30
job:
  executable: orchestrator
  args: ["--scene", "pile", "--objects", "10", "--out", "${RUN_DIR}/episodes"]
