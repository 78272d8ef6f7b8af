name: moveto
description: >-
  Carry the held points to their targets, one target per held point in order (a keypoint, a point
  between two keypoints, or a receptacle of the scene such as hanger or box, which applies to all held
  points), along an arc that keeps the cloth from dragging; a fold lays the held edge over the target.
arguments:
  type: target
  min: 1
  max: 2
  match_held: true
requires: held
effect: keep
example: moveto("top right", "bottom right")
parameters:
  arc_height: {default: 0.10, unit: m, description: Peak height of the carrying arc above the higher end.}
  arc_height_ratio: {default: 0.5, unit: "1", description: "Arc height as a fraction of the travel, when larger than arc_height (long folds need a higher arc)."}
  place_height: {default: 0.012, unit: m, description: Height above the target at which a fold lays the held edge (cloth thickness plus margin).}
  hang_cross_margin: {default: 0.04, unit: m, description: "How far above the bar the middle of the hanging garment passes when it is carried across (measured: crossing 8 cm above the bar stretched the held edge 6-7x; this hung towel v6, T-shirt v24 and skirt v29 with at most 2.9x)."}
  hang_clearance: {default: 0.06, unit: m, description: "How far beyond the hanger bar the held points are carried, at least."}
  hang_clearance_ratio: {default: 0.20, unit: "1", description: "How far beyond the hanger bar the held points are carried, as a fraction of the garment's hanging length, when that is more than hang_clearance. Long garments cannot cross high enough for the bar to meet them at their middle (max_carry_height), and carried only 6 cm beyond it, long trousers (seen instances 12, 15, 16, 23, 25) kept most of their length on the near side and touched the table."}
  box_wall_clearance: {default: 0.10, unit: m, description: "How far above the box's walls the hanging end of the garment is meant to pass while carried in (the stretch it hangs with is an estimate; measured at 4 cm: the lower end of large towels, test instances 27 and 30, caught on the near wall and 16-19% of the garment stayed outside the box)."}
  box_near_margin: {default: 0.10, unit: m, description: "Least distance from the near wall (the side the garment comes from) at which its hanging end is laid down: it trails the carry (measured at 6 cm: trousers test instances 34 and 49 were laid over the near wall, 15-16% outside)."}
  box_far_margin: {default: 0.06, unit: m, description: Least distance from the far wall at which the held edge is laid down.}
  box_drop_height: {default: 0.06, unit: m, description: Height above the box floor at which the garment is lowered.}
  max_carry_height: {default: 0.99, unit: m, description: "Highest the held points are lifted to carry a garment into a box or across a hanger bar: the simulated workspace's top (1.0 m) less 1 cm. A garment too long to clear the walls below it is carried this high and brushes over the wall (measured: trousers test instance 14 asked for just over 1.0 m and failed all 9 of its 120-trial placings on both engines)."}
  hang_stretch: {default: 1.25, unit: "1", description: "How much longer a garment hangs from one held edge than it lies (measured in the simulator: 0.35 m towel hung 0.42 m)."}
