name: unfold
description: >-
  Flattening: pick up one keypoint and lay it where the flat garment would have it, as fitted to the
  other visible keypoints (e.g. a sleeve or leg folded over the body); the gripper closes, lifts,
  carries it along an arc, lays it down and lets go. Uses one arm; nothing may be held before.
arguments:
  type: keypoint
  min: 1
  max: 1
requires: free_arms
effect: keep
example: unfold("left sleeve")
parameters:
  lift_height: {default: 0.08, unit: m, description: "Height the picked point is lifted to."}
  grasp_radius: {default: 0.025, unit: m, description: "Cloth nodes within this distance of the point are held."}
  place_height: {default: 0.02, unit: m, description: "Height above the table at which it is let go."}
  arc_height: {default: 0.08, unit: m, description: "Peak of the carrying arc above the straight line."}
  settle_time: {default: 0.5, unit: s, description: "Time the cloth is given to settle after letting go."}
