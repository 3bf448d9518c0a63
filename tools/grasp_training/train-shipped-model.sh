#!/usr/bin/env bash
# Reproduces the shipped grasp model services/inference/models/grasp_model.agdds-grasp-model
# (docs/grasp_model.md, Training): the same scenes (by seed), seed and settings, 2 threads.
# Usage: bash tools/grasp_training/train-shipped-model.sh [DATASET_DIR [SAMPLED_FILE]]
#   (defaults data/grasp_dataset and data/grasp_sampled/sampled_train_model3bb32a26.zst: the
#   labelled scenes, and the earlier model's own samples executed in the floating trial, merged
#   into their scenes as hard negatives; the one file, not the folder, which gains later rounds)
# The run checkpoints into build/grasp_training.ckpt after every epoch: rerun the same command to
# continue a stopped run (bitwise the same weights). The training-set hash printed at the start
# must read TRAINING_SET_HASH below, else the shards hold other scenes under these seeds (or
# other sampled labels).
set -euo pipefail
cd "$(dirname "$0")/../.."
DATA="${1:-data/grasp_dataset}"
SAMPLED="${2:-data/grasp_sampled/sampled_train_model3bb32a26.zst}"
SEEDS="0-94,100-121"
TRAINING_SET_HASH="fnv1a64:51dfcf1f6af87789"
EPOCHS=30
BUILD_DIR="${BUILD_DIR:-build}"
cmake --build "$BUILD_DIR" -j2 --target agdds_train_grasp_model
"$BUILD_DIR/bin/agdds_train_grasp_model" --data "$DATA" --data "$SAMPLED" --seeds "$SEEDS" --epochs "$EPOCHS" --seed 1 --threads 2 \
  --decay-every 10 --checkpoint "$BUILD_DIR/grasp_training.ckpt" \
  --out services/inference/models/grasp_model.agdds-grasp-model \
  --history services/inference/models/grasp_model_training.json \
  --curves docs/images/grasp_training_curves.png
grep -q "\"training_set_hash\": \"$TRAINING_SET_HASH\"" services/inference/models/grasp_model_training.json ||
  { echo "training set hash differs from $TRAINING_SET_HASH: other scenes under these seeds" >&2; exit 1; }
