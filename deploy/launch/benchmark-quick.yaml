# A quick look at the benchmark (run-benchmark.sh --quick): a 160 x 120 camera and 200 mapping
# steps per view instead of 320 x 240 and 1000; not the reference settings.
name: benchmark-quick
services:
  - name: arm_sim
    executable: arm_sim_service
    args: ["--width", "160", "--height", "120"]
    ready_timeout_s: 30
  - name: mapping
    executable: mapping_service
    args: ["--steps-per-view", "200", "--downsample", "1"]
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
