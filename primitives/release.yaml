name: release
description: Open the grippers (both, or the named arm) and retreat upward.
arguments:
  type: arm
  min: 0
  max: 1
requires: held
effect: release
example: release()
parameters:
  retreat_height: {default: 0.08, unit: m, description: How far the opened gripper moves up.}
  settle_time: {default: 0.5, unit: s, description: Time the cloth is given to settle after release.}
  drape_max_stretch: {default: 5.0, unit: "1", description: "Over the hanger bar, do not let go if a mesh edge within two rings of the held nodes is stretched more than this (measured on 20 PyBullet hang trials, docs/bench.md: 2.1-4.0x where the garment slid over the bar and hung, 5.5-6.2x where it snagged)."}
  drape_min_past_share: {default: 0.12, unit: "1", description: "Over the hanger bar, do not let go unless this share of the garment's nodes is past the bar (measured on the same trials: 0.18-0.62 where it hung, 0.05-0.17 where it snagged)."}
