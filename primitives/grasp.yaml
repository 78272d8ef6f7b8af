name: grasp
description: >-
  Pick the cloth up at one or two contact points: approach above each point, descend, close the gripper,
  lift. Two points use both arms, assigned so that the arms do not cross.
arguments:
  type: keypoint
  min: 1
  max: 2
requires: free_arms
effect: acquire
example: grasp("top left", "top right")
parameters:
  approach_height: {default: 0.08, unit: m, description: Height above the contact point to approach from.}
  lift_height:
    default: 0.10
    unit: m
    description: >-
      Height the held points are lifted to after closing. Folds lift only a little: the moveto arc
      then turns the edge about the fold line, while 10 cm straight up first dragged the unmoved part
      of a small folded stack 4.3 cm toward the fold (the towel's third fold; 10 trials a fold task on
      MuJoCo with the stack grasp by faces: 0.10 -> 0.035 took folding 223 -> 228 of 230, the towel
      three times 7 -> 10; 0.02 lost a trousers storage fold, docs/bench.md "Folds that keep their
      stack").
    by_family: {fold: 0.035}
  grasp_radius: {default: 0.025, unit: m, description: Cloth nodes within this distance of the point are held.}
  grasp_depth: {default: 0.002, unit: m, description: Height above the table at which the gripper closes.}
  stack_radius:
    default: 0.0
    unit: m
    description: >-
      The fingers pinch every layer of the stack within this horizontal distance of the point, as a
      gripper closing at the table does; 0: the patch around the point in the layer it lies in. Folds
      take the stack (10 trials a task, the same seeds: folding 180 -> 203 of 210 on MuJoCo, 189 -> 192
      on PyBullet; the towel three times 0 -> 7 and 2 -> 4); flattening, hanging and placing keep the
      patch (with the stack MuJoCo's flattening fell 34 -> 29 of 40, PyBullet's placing 37 -> 35,
      hanging 40 -> 39 on both; docs/sim.md).
    by_family: {fold: 0.015}
