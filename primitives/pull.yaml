name: pull
description: >-
  Stretch the cloth to flatten it: move the two held points apart along the line between them by the
  stretch ratio of their distance.
arguments:
  type: keypoint
  min: 0
  max: 0
requires: two_held
effect: keep
example: pull()
parameters:
  stretch_ratio: {default: 0.10, unit: "1", description: Fraction of the gripper distance the points move apart (10% in the paper).}
