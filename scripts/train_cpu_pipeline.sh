#!/usr/bin/env bash
# The measured CPU runs of docs/perception.md, one after another at one torch thread (the machine is
# shared): the default checkpoint (MAE pre-training on 2-frame clips, mask 0.75, then fine-tuning),
# the from-scratch baseline, the masking-ratio ablation (0.5, 0.9), single-frame pre-training, and
# from scratch with the orientation loss.
# Equal budgets: every pre-training PRE_STEPS steps, every fine-tuning FT_STEPS steps, batch 16.
# Re-running the script resumes: finished runs are skipped, an interrupted one continues (--resume).
set -euo pipefail
command -v clasp >/dev/null || { echo "clasp not on PATH: activate the venv (. .venv/bin/activate)" >&2; exit 2; }
DATA=${DATA:-data/kp-v1}
WORK=${WORK:-runs/perception}
PRE_STEPS=${PRE_STEPS:-500}
FT_STEPS=${FT_STEPS:-700}
mkdir -p "$WORK"

run() {  # run NAME COMMAND...: skip when finished, resume when started
  local name=$1; shift
  if [ -f "$WORK/$name/done" ]; then return; fi
  local resume=()
  if [ -f "$WORK/$name/state.pt" ]; then resume=(--resume); fi
  clasp "$@" --out "$WORK/$name" --threads 1 "${resume[@]}" --json > "$WORK/$name.summary.json"
  touch "$WORK/$name/done"
}

evaluate() {  # evaluate NAME: test-split metrics of a fine-tuned run
  [ -f "$WORK/$1.test.json" ] || clasp eval keypoints --data "$DATA" --checkpoint "$WORK/$1/keypoints.pt" \
    --split test --json-out "$WORK/$1.test.json" > "$WORK/$1.test.txt"
}

run pre-m75-t2 train pretrain --data "$DATA" --steps "$PRE_STEPS" --mask-ratio 0.75 --frames 2
run ft-m75-t2 train keypoints --data "$DATA" --steps "$FT_STEPS" --init "$WORK/pre-m75-t2/mae.pt"
evaluate ft-m75-t2
run ft-scratch train keypoints --data "$DATA" --steps "$FT_STEPS"
evaluate ft-scratch
run pre-m50-t2 train pretrain --data "$DATA" --steps "$PRE_STEPS" --mask-ratio 0.5 --frames 2
run ft-m50-t2 train keypoints --data "$DATA" --steps "$FT_STEPS" --init "$WORK/pre-m50-t2/mae.pt"
evaluate ft-m50-t2
run pre-m90-t2 train pretrain --data "$DATA" --steps "$PRE_STEPS" --mask-ratio 0.9 --frames 2
run ft-m90-t2 train keypoints --data "$DATA" --steps "$FT_STEPS" --init "$WORK/pre-m90-t2/mae.pt"
evaluate ft-m90-t2
run pre-m75-t1 train pretrain --data "$DATA" --steps "$PRE_STEPS" --mask-ratio 0.75 --frames 1
run ft-m75-t1 train keypoints --data "$DATA" --steps "$FT_STEPS" --init "$WORK/pre-m75-t1/mae.pt"
evaluate ft-m75-t1
run ft-scratch-orient train keypoints --data "$DATA" --steps "$FT_STEPS" --orientation-weight 0.2
evaluate ft-scratch-orient
echo "all runs done: $WORK"
