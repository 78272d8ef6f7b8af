#!/usr/bin/env bash
# The CPU recipe of the shipped keypoint checkpoint (clasp_cli/perception/checkpoints/keypoints-default.pt),
# exactly as it was run on 2026-12-16 (2-core machine; docs/perception.md has the times and results):
#   1. pre-training data: 6000 training sequences, uniform yaw;
#   2. fine-tuning data: 6000 training sequences, half of them near the canonical pose (+-25 degrees);
#   3. MAE-ST pre-training, 2-frame clips, mask 0.75, 3000 steps of 16 (two torch threads);
#   4. keypoint fine-tuning from that encoder with the orientation auxiliary loss, 4000 steps of 16
#      (one thread; the from-scratch run of step 5 ran beside it on the other core);
#   5. the same fine-tuning from scratch (no stage 1), for the comparison;
#   6. test-split evaluation on the uniform-yaw Table I data (data/kp-v2) and on the fine-tuning data's;
#   7. (2026-12-17, the shorts and dress cards of issue 18) data with all six garments (2400 training
#      sequences, seed 3, half near-upright) and 2000 more fine-tuning steps from step 6's checkpoint
#      (`--resume-from` grows its head: the new channels start from their neighbours'), one thread,
#      39 minutes beside a bench run; then the same evaluations.
# Same seeds and thread counts give the same weights. Re-running skips finished steps and resumes an
# interrupted training run (state.pt + --resume).
#
#   . .venv/bin/activate && bash scripts/train_default_checkpoint.sh
#   cp runs/default/ft6/keypoints.pt clasp_cli/perception/checkpoints/keypoints-default.pt
set -euo pipefail
command -v clasp >/dev/null || { echo "clasp not on PATH: activate the venv (. .venv/bin/activate)" >&2; exit 2; }
WORK=${WORK:-runs/default}
mkdir -p "$WORK"

dataset() {  # dataset DIR ARGS...: make it, or complete an interrupted one
  local dir=$1; shift
  local resume=()
  if [ -f "$dir/manifest.json" ]; then resume=(--resume); fi
  clasp dataset generate "$dir" --val-sequences 96 --test-sequences 192 --workers 2 "${resume[@]}" "$@"
}

train() {  # train NAME THREADS ARGS...: skip when finished, resume when started
  local name=$1 threads=$2; shift 2
  if [ -f "$WORK/$name/done" ]; then return; fi
  local resume=()
  if [ -f "$WORK/$name/state.pt" ]; then resume=(--resume); fi
  clasp train "$@" --out "$WORK/$name" --threads "$threads" "${resume[@]}" --json > "$WORK/$name.summary.json"
  touch "$WORK/$name/done"
}

dataset data/kp-v2 --sequences 1600
dataset data/kp-v3 --sequences 6000 --seed 1
dataset data/kp-v4 --sequences 6000 --seed 2 --upright-share 0.5
train pre 2 pretrain --data data/kp-v3 --steps 3000 --mask-ratio 0.75 --frames 2
train ft 1 keypoints --data data/kp-v4 --init "$WORK/pre/mae.pt" --steps 4000 --orientation-weight 0.2
train ft-scratch 1 keypoints --data data/kp-v4 --steps 4000 --orientation-weight 0.2  # the comparison
for run in ft ft-scratch; do
  for data in kp-v2 kp-v4; do
    clasp eval keypoints --data "data/$data" --checkpoint "$WORK/$run/keypoints.pt" --split test \
      --json-out "$WORK/$run.$data.test.json"
  done
  python benchmarks/detector_on_scenes.py --checkpoint "$WORK/$run/keypoints.pt" --json "$WORK/$run.scenes.json"
done

# 7. The six-garment fine-tuning (the shipped file since 2026-12-17).
dataset data/kp-v5 --sequences 2400 --seed 3 --upright-share 0.5
train ft6 1 keypoints --data data/kp-v5 --resume-from "$WORK/ft/keypoints.pt" --steps 6000 --orientation-weight 0.2
for data in kp-v2 kp-v5; do
  clasp eval keypoints --data "data/$data" --checkpoint "$WORK/ft6/keypoints.pt" --split test \
    --json-out "$WORK/ft6.$data.test.json"
done
python benchmarks/detector_on_scenes.py --checkpoint "$WORK/ft6/keypoints.pt" --json "$WORK/ft6.scenes.json"
