#!/usr/bin/env bash
# Generates (or resumes) the grasp dataset: scene seeds 0..END in shards of 25, JOBS shards at a
# time, into data/grasp_dataset/. Every shard resumes after its last complete scene, so this is
# the command to continue an interrupted generation too. Progress: data/grasp_dataset/logs/.
# Usage: bash tools/grasp_dataset/generate-dataset.sh [END (default 200)] [JOBS (default 2)]
set -euo pipefail
cd "$(dirname "$0")/../.."
END=${1:-200}
JOBS=${2:-2}
BIN=${BUILD_DIR:-build}/bin/agdds_grasp_dataset
[ -x "$BIN" ] || cmake --build "${BUILD_DIR:-build}" --target agdds_grasp_dataset
mkdir -p data/grasp_dataset/logs
start=$(date +%s)
seq 0 25 $((END - 1)) | xargs -P "$JOBS" -I{} sh -c \
  'first={}; last=$((first + 25)); echo "shard $first:$last"; '"$BIN"' --seeds $first:$last --out-dir data/grasp_dataset \
     > data/grasp_dataset/logs/shard_$first.log 2>&1 || echo "shard $first:$last failed: see data/grasp_dataset/logs/shard_$first.log"'
echo "generate-dataset: seeds 0:$END done in $(( $(date +%s) - start )) s"
