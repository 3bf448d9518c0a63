# LAN deployment, host B (docs/deploy.md): the bigger box, mapping and the grasp model. No job: the
# services run until the launcher is stopped (Ctrl-C, SIGTERM, systemctl stop).
name: lan_host_b
services:
  - name: mapping
    executable: mapping_service
    args: ["--steps-per-view", "1000"]
    ready_timeout_s: 30
    restart: on-failure
  - name: inference
    executable: inference_service
    ready_timeout_s: 30
    restart: on-failure
