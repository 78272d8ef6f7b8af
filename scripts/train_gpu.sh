#!/usr/bin/env bash
# Train the shipped keypoint checkpoint on a GPU machine (prepared for the project's H100/H200 loans):
# a larger dataset made with all cores, longer MAE pre-training on 4-frame clips, longer fine-tuning,
# then the test-split evaluation. The default model size is kept so the file stays small (fp16, ~6 MB);
# pass --dim/--depth/--heads to `train pretrain` for a larger one.
#
#   bash scripts/train_gpu.sh            # one GPU; then: cp runs/gpu/ft/keypoints.pt \
#                                        #   clasp_cli/perception/checkpoints/keypoints-default.pt
#   bash scripts/train_gpu.sh 4          # four GPUs of this machine: torchrun, data-parallel (DDP)
#
# Several GPUs: one process per GPU, BATCH is per process (the global batch is GPUS x BATCH) and the
# learning rates are not scaled for you: set PRE_LR / FT_LR (e.g. x sqrt(GPUS)) when the global batch
# grows. Rank 0 alone writes checkpoints and logs.
# Resumable: re-running continues each stage where it stopped (state.pt + --resume), with one GPU or N.
set -euo pipefail
GPUS=${1:-${GPUS:-1}}
[[ "$GPUS" =~ ^[1-9][0-9]*$ ]] || { echo "usage: $0 [GPU count >= 1]" >&2; exit 2; }
DATA=${DATA:-data/kp-gpu}
WORK=${WORK:-runs/gpu}
WORKERS=${WORKERS:-$(nproc)}
SEQUENCES=${SEQUENCES:-20000}
VAL_SEQUENCES=${VAL_SEQUENCES:-400}
TEST_SEQUENCES=${TEST_SEQUENCES:-800}
PRE_STEPS=${PRE_STEPS:-20000}
FT_STEPS=${FT_STEPS:-20000}
PRE_LR=${PRE_LR:-1.5e-3}
FT_LR=${FT_LR:-1e-3}
BATCH=${BATCH:-128}
DEVICE=${DEVICE:-cuda}  # cpu: a smoke test of the recipe (with GPUS > 1, DDP over gloo)
if [ "$GPUS" -gt 1 ]; then
  per=$(( $(nproc) / GPUS )); [ "$per" -ge 1 ] || per=1; [ "$per" -le 8 ] || per=8
  DEVICE_THREADS=${DEVICE_THREADS:-$per}  # the cores shared out among the processes
  launch=(torchrun --standalone --nproc_per_node="$GPUS" -m clasp_cli)
else
  DEVICE_THREADS=${DEVICE_THREADS:-8}
  launch=(clasp)
fi

if [ -f "$DATA/manifest.json" ]; then resume=(--resume); else resume=(); fi
clasp dataset generate "$DATA" --sequences "$SEQUENCES" --val-sequences "$VAL_SEQUENCES" \
  --test-sequences "$TEST_SEQUENCES" --upright-share 0.5 --workers "$WORKERS" "${resume[@]}"

stage() {  # stage NAME ARGS...
  local name=$1; shift
  local resume=()
  if [ -f "$WORK/$name/state.pt" ]; then resume=(--resume); fi
  "${launch[@]}" train "$@" --device "$DEVICE" --out "$WORK/$name" --threads "$DEVICE_THREADS" \
    --batch-size "$BATCH" "${resume[@]}"
}
stage pre pretrain --data "$DATA" --steps "$PRE_STEPS" --frames 4 --mask-ratio 0.75 --lr "$PRE_LR"
stage ft keypoints --data "$DATA" --steps "$FT_STEPS" --init "$WORK/pre/mae.pt" --lr "$FT_LR" --eval-every 2000 \
  --orientation-weight 0.2
clasp eval keypoints --data "$DATA" --checkpoint "$WORK/ft/keypoints.pt" --json-out "$WORK/ft.test.json"
