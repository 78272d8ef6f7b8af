# yaml-language-server: $schema=../docs/schema/task.schema.json
id: hang-shorts
family: hang
garment: shorts
split: unseen
description: Lift the shorts by the legs, carry them over the hanger bar and let them drape.
instructions:
  - hang the shorts on the hanger
  - put the shorts on the hanger
  - hang up the shorts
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
