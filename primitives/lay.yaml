name: lay
description: >-
  Flattening: lay the stretched, hanging garment down flat: lower it until its lowest point nearly
  touches the table, then keep lowering while moving back toward the robot as far as it descends, so
  that the cloth is laid out rather than dropped in a heap; open both grippers just above the table,
  retreat upward and let the cloth settle. Follows stretch().
arguments:
  type: keypoint
  min: 0
  max: 0
requires: two_held
effect: release
example: lay()
parameters:
  touch_clearance: {default: 0.03, unit: m, description: Height of the garment's lowest point above the table when the laying-back motion starts.}
  release_height: {default: 0.04, unit: m, description: "Height at which the grippers open (2 cm sent nodes through the table, measured)."}
  back_ratio: {default: 1.0, unit: "1", description: Horizontal travel back per metre of descent while laying down.}
  pause: {default: 0.3, unit: s, description: "Time held at the release height before opening, so the cloth comes to rest on the table."}
  retreat_height: {default: 0.08, unit: m, description: How far the opened grippers move up.}
  settle_time: {default: 0.5, unit: s, description: Time the cloth is given to settle after release.}
  speed: {default: 0.5, unit: "1", description: "Fraction of the arms' speed and acceleration limits (accelerations: its square) for lowering and laying back."}
