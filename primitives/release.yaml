name: release
description: Open the grippers (both, or the named arm), retreat upward and out to each arm's own side.
arguments:
  type: arm
  min: 0
  max: 1
requires: held
effect: release
example: release()
parameters:
  retreat_height: {default: 0.08, unit: m, description: How far the opened gripper moves up.}
  park_distance: {default: 0.15, unit: m, description: "Then how far it moves out to its own side (left arm -x, right arm +x), leaving the middle to the other hand: two real hands hovering where they let go met the next carried edge or each other as they turned (python benchmarks/robot_reach.py, docs/robot.md)."}
  settle_time: {default: 0.5, unit: s, description: Time the cloth is given to settle after release.}
  drape_max_stretch: {default: 5.0, unit: "1", description: "Over the hanger bar, do not let go if a mesh edge within two rings of the held nodes is stretched more than this (python benchmarks/drape_report.py docs/bench/hang-drape-s3.jsonl docs/bench/hang-drape-old-crossing-s3.jsonl, 40 PyBullet hang trials, docs/loop.md: 1.9-4.4x where it was let go, 5.2-11.6x where it was found snagged)."}
  drape_min_past_share: {default: 0.12, unit: "1", description: "Over the hanger bar, do not let go unless this share of the garment's nodes is past the bar (the same trials: 0.19-0.71 where it was let go, 0.02-0.31 where it was found snagged; stretch is the sharper sign)."}
