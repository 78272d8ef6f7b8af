name: pull
description: >-
  Stretch the cloth to flatten it: lift the two held points so the cloth hangs, move them apart along
  the line between them by the stretch ratio of their distance, and lay the stretched cloth down flat.
arguments:
  type: keypoint
  min: 0
  max: 0
requires: two_held
effect: keep
example: pull()
parameters:
  stretch_ratio: {default: 0.10, unit: "1", description: Fraction of the gripper distance the points move apart (10% in the paper).}
  pull_height: {default: 0.30, unit: m, description: "Height the held points rise to before stretching, so the cloth hangs and untangles."}
  lay_ratio: {default: 0.0, unit: "1", description: "Sweep while lowering, as a fraction of the gripper distance, away from the garment's centre: lays the cloth out behind the held edge."}
  lay_height: {default: 0.02, unit: m, description: Height above the table at which the sweep ends.}
