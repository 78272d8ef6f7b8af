# yaml-language-server: $schema=../docs/schema/task.schema.json
id: hang-trousers
family: hang
garment: trousers
split: seen
description: Lift the trousers by two points, carry it over the hanger bar and let it drape.
instructions:
  - hang the trousers on the hanger
  - put the trousers on the hanger
  - hang up the trousers
initial_state: flat
scene:
  hanger: {position: [0.0, 0.42, 0.55], yaw_deg: 0, length: 0.8, radius: 0.01}
success:
  criterion: hang
  clearance: 0.005
  settle_time: 2.0
example_plan:
  - grasp: [left leg outer, right leg outer]
  - moveto: [hanger]
  - release: []
