name: stretch
description: >-
  Flattening: lift the two held points until the garment hangs free of the table, then hold them
  apart at the held edge's flat length, level, over the middle of the table, with the edge across the
  robot's view; the garment hangs still, ready to be laid down (lay).
arguments:
  type: keypoint
  min: 0
  max: 0
requires: two_held
effect: keep
example: stretch()
parameters:
  stretch_ratio: {default: 1.0, unit: "1", description: "Gripper distance as a fraction of the held edge's estimated flat length (measured on T-shirts: 0.9 left the edge sagging, 1.0 best, 1.1 no better)."}
  hang_stretch: {default: 1.35, unit: "1", description: "Lift height per metre of the garment's estimated flat extent below the held edge (a hanging garment stretches 1.04-1.22x under its weight, measured)."}
  lift_clearance: {default: 0.03, unit: m, description: "Added to the lift height."}
  min_lift_height: {default: 0.45, unit: m, description: "Lowest height the held points are lifted to."}
  max_lift_height: {default: 0.95, unit: m, description: "Highest lift (the workspace's top is 1.0 m)."}
  hold_time: {default: 0.4, unit: s, description: "Time the stretched garment is held still so that its swing dies down."}
  speed: {default: 0.8, unit: "1", description: "Fraction of the arms' speed limits (accelerations: its square) for lifting and spreading."}
