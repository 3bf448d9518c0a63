# One active-grasp episode on this host: every service its own process (agdds_launch starts them,
# waits for READY, runs the orchestrator as the job, then stops them). More orchestrator flags go
# after --, e.g. agdds_launch deploy/launch/episode.yaml -- --seed 9 --method fisherrf
name: episode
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
  args: ["--scene", "pile", "--seed", "7", "--objects", "10", "--method", "activegrasp", "--out", "${RUN_DIR}/episode"]
