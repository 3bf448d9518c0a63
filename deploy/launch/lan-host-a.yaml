# LAN deployment, host A (docs/deploy.md): the simulator and the episode. The discovery server runs
# here too (deploy/systemd/agdds-discovery.service). Run with this host's profile:
#   AGDDS_DDS_PROFILE=/etc/agdds/profile.xml agdds_launch deploy/launch/lan-host-a.yaml -- --seed 9
# The job waits for mapping, inference (host B) and view_selection (host C) like any episode.
name: lan_host_a
services:
  - name: arm_sim
    executable: arm_sim_service
    args: ["--width", "320", "--height", "240"]
    ready_timeout_s: 30
    restart: on-failure
job:
  executable: orchestrator
  args: ["--scene", "pile", "--seed", "7", "--objects", "10", "--method", "activegrasp", "--out", "${RUN_DIR}/episode",
         "--service-timeout-s", "60"]
