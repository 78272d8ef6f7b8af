name: grasp_extremes
description: >-
  Flattening, when the keypoints a lay-out needs are hidden or bunched together on a pile: pick the
  garment up with both arms at the two points of its silhouette (the camera's garment mask) that lie
  farthest apart, a little inside the outline; stretch() and lay() follow as after a grasp of two
  keypoints. Takes no arguments: the points come from the observation.
arguments:
  type: keypoint
  min: 0
  max: 0
requires: free_arms
holds: 2
effect: acquire
example: grasp_extremes()
parameters:
  inset: {default: 0.015, unit: m, description: "How far inside the outline, along the line between the two ends, each arm closes (the outline pixel itself may be the cloth's very edge, with no node under it)."}
  min_gap: {default: 0.05, unit: m, description: "Least distance between the two ends: a smaller silhouette has no two points to hold apart."}
  approach_height: {default: 0.08, unit: m, description: Height above the contact point to approach from.}
  lift_height: {default: 0.10, unit: m, description: Height the held points are lifted to after closing.}
  grasp_radius: {default: 0.025, unit: m, description: Cloth nodes within this distance of the point are held (as grasp).}
  grasp_depth: {default: 0.002, unit: m, description: Height above the surface at which the gripper closes.}
  stack_radius: {default: 0.0, unit: m, description: "0: the patch around the point in the layer it lies in, as grasp does in flattening."}
