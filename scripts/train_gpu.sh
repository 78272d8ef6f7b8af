#!/usr/bin/env bash
# Train the shipped keypoint checkpoint on a GPU machine (prepared for the project's H100/H200 loans):
# a larger dataset made with all cores, longer MAE pre-training on 4-frame clips, longer fine-tuning,
# then the test-split evaluation. The default model size is kept so the file stays small (fp16, ~6 MB);
# pass --dim/--depth/--heads to `train pretrain` for a larger one.
#
#   bash scripts/train_gpu.sh            # then: cp runs/gpu/ft/keypoints.pt \
#                                        #   clasp_cli/perception/checkpoints/keypoints-default.pt
# Resumable: re-running continues each stage where it stopped (state.pt + --resume).
set -euo pipefail
DATA=${DATA:-data/kp-gpu}
WORK=${WORK:-runs/gpu}
WORKERS=${WORKERS:-$(nproc)}
PRE_STEPS=${PRE_STEPS:-20000}
FT_STEPS=${FT_STEPS:-20000}
BATCH=${BATCH:-128}
DEVICE_THREADS=${DEVICE_THREADS:-8}

if [ -f "$DATA/manifest.json" ]; then resume=(--resume); else resume=(); fi
clasp dataset generate "$DATA" --sequences 20000 --val-sequences 400 --test-sequences 800 \
  --upright-share 0.5 --workers "$WORKERS" "${resume[@]}"

stage() {  # stage NAME ARGS...
  local name=$1; shift
  local resume=()
  if [ -f "$WORK/$name/state.pt" ]; then resume=(--resume); fi
  clasp train "$@" --device cuda --out "$WORK/$name" --threads "$DEVICE_THREADS" --batch-size "$BATCH" \
    "${resume[@]}"
}
stage pre pretrain --data "$DATA" --steps "$PRE_STEPS" --frames 4 --mask-ratio 0.75 --lr 1.5e-3
stage ft keypoints --data "$DATA" --steps "$FT_STEPS" --init "$WORK/pre/mae.pt" --lr 1e-3 --eval-every 2000 \
  --orientation-weight 0.2
clasp eval keypoints --data "$DATA" --checkpoint "$WORK/ft/keypoints.pt" --json-out "$WORK/ft.test.json"
