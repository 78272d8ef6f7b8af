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
