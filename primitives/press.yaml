name: press
description: >-
  Press down along the table normal by the press depth to smooth wrinkles, at the given keypoints, or,
  with no argument, along the held edge.
arguments:
  type: keypoint
  min: 0
  max: 4
requires: none
effect: keep
example: press("left middle", "right middle")
parameters:
  press_depth: {default: 0.01, unit: m, description: How far below the cloth surface the press goes (1 cm in the paper).}
  approach_height: {default: 0.05, unit: m, description: Height above the point to approach from.}
