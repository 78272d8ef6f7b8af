name: stretch
description: >-
  Flattening: lift the two held points until the garment hangs free of the table, then hold them
  apart at the stretch ratio of the held edge's flat length, level, over the middle of the table,
  with the edge across the robot's view; the garment hangs still, ready to be laid down (lay).
arguments:
  type: keypoint
  min: 0
  max: 0
requires: two_held
effect: keep
example: stretch()
parameters:
  stretch_ratio: {default: 0.95, unit: "1", description: "Gripper distance as a fraction of the held edge's estimated flat length (1 is taut)."}
  lift_clearance: {default: 0.12, unit: m, description: "How far the garment's lowest point should hang above the table, over its estimated hanging length."}
  min_lift_height: {default: 0.45, unit: m, description: Lowest height the held points are lifted to.}
  max_lift_height: {default: 0.95, unit: m, description: "Highest lift (the workspace's top is 1.0 m)."}
  hold_time: {default: 0.3, unit: s, description: Time the stretched garment is held still so that its swing dies down.}
  speed: {default: 0.5, unit: "1", description: "Fraction of the arms' speed and acceleration limits (accelerations: its square) for lifting and spreading."}
