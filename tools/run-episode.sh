#!/usr/bin/env bash
# Installs what is needed, builds, and runs the main job: one active-grasp episode with every
# service as its own process (agdds_launch + deploy/launch/episode.yaml), with progress lines and a
# report (markdown, JSON and PNG pictures) in out/.
# Usage: bash tools/run-episode.sh [extra agdds_launch flags, e.g. --domain 5]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
JOBS=${JOBS:-$(nproc)}

bash tools/install-deps.sh
mkdir -p "$BUILD_DIR"
echo "== configure + build the episode's binaries ($BUILD_DIR)"
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release > "$BUILD_DIR/configure.log" 2>&1 \
  || { cat "$BUILD_DIR/configure.log"; exit 1; }
set +e
cmake --build "$BUILD_DIR" -j"$JOBS" --target agdds_launch orchestrator arm_sim_service mapping_service inference_service view_selection_service 2>&1 \
  | tee "$BUILD_DIR/build-episode.log" | grep --line-buffered -E "Built target|error:"
rc=${PIPESTATUS[0]}
set -e
[ "$rc" -eq 0 ] || { echo "== build FAILED (log: $BUILD_DIR/build-episode.log)"; exit 1; }

fastdds shm clean > /dev/null 2>&1 || true
run_dir="out/episode-$(date +%Y%m%d-%H%M%S)"
echo "== episode (run folder $run_dir)"
"$BUILD_DIR/bin/agdds_launch" deploy/launch/episode.yaml --run-dir "$run_dir" "$@"
