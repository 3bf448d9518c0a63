# LAN deployment, host C (docs/deploy.md): view selection. No job: runs until stopped.
name: lan_host_c
services:
  - name: view_selection
    executable: view_selection_service
    ready_timeout_s: 30
    restart: on-failure
