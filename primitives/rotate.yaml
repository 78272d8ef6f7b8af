name: rotate
description: >-
  Rotate what is held about the vertical axis through the held points' centre by the given angle in
  degrees (counter-clockwise seen from above); used to align the garment with the hanger.
arguments:
  type: number
  min: 1
  max: 1
  unit: deg
  range: [-360, 360]
requires: held
effect: keep
example: rotate(90)
parameters:
  max_step_deg: {default: 15, unit: deg, description: Angular spacing of the waypoints along the rotation arc.}
