name: lay
description: >-
  Flattening: lay the stretched, hanging garment down flat: lower it until its lowest point nearly
  touches the table, then keep lowering while moving back toward the robot as far as it descends, drag
  the held edge back along the table so the cloth is pulled smooth, open both grippers just above the
  table, retreat upward and let the cloth settle. Follows stretch(); the garment ends centred on the
  table.
arguments:
  type: keypoint
  min: 0
  max: 0
requires: two_held
effect: release
example: lay()
parameters:
  hang_stretch: {default: 1.2, unit: "1", description: "How far the garment hangs below the held edge per metre of its estimated flat extent (1.04-1.22 measured)."}
  touch_clearance: {default: 0.01, unit: m, description: "Height of the garment's lowest point above the table when the laying-back motion starts."}
  release_height: {default: 0.02, unit: m, description: "Height of the held edge while laying back and dragging, and where the grippers open."}
  back_ratio: {default: 1.0, unit: "1", description: "Horizontal travel back per metre of descent while laying down."}
  drag_distance: {default: 0.25, unit: m, description: "How far the laid edge is dragged back along the table before release (T-shirts, one cycle: none 0.70, 10 cm 0.73, 25 cm 0.96 coverage, measured)."}
  pause: {default: 0.3, unit: s, description: "Time held at the release height before opening, so the cloth comes to rest on the table."}
  retreat_height: {default: 0.10, unit: m, description: "How far the opened grippers move up."}
  settle_time: {default: 0.5, unit: s, description: "Time the cloth is given to settle after release."}
  speed: {default: 0.5, unit: "1", description: "Fraction of the arms' speed limits (accelerations: its square) for lowering and laying back."}
  drag_speed: {default: 0.2, unit: "1", description: "Fraction of the arms' speed limits for the drag along the table."}
