# One active-grasp episode on this host: every service its own process (agdds_launch starts them,
# waits for READY, runs the orchestrator as the job, then stops them). Services that do not exist
# in this build yet are absent here; the orchestrator reports which stages it could not run.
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
job:
  executable: orchestrator
  args: ["--scene", "pile", "--seed", "7", "--objects", "10", "--out", "${RUN_DIR}/episode"]
