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
  drape_max_stretch: {default: 4.0, unit: "1", description: "Over the hanger bar, do not let go if a mesh edge near the grippers is stretched more than this (measured: draped garments 1.3-2.9x, garments snagged on the bar 6.3-6.9x)."}
  drape_min_past_share: {default: 0.12, unit: "1", description: "Over the hanger bar, do not let go unless this share of the garment is past the bar (measured: hung garments had 59-172 nodes past it, ones that slid off 22-37)."}
