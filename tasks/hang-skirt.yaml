# yaml-language-server: $schema=../docs/schema/task.schema.json
id: hang-skirt
family: hang
garment: skirt
split: unseen
description: Lift the skirt by two points, carry it over the hanger bar and let it drape.
instructions:
  - hang the skirt on the hanger
  - put the skirt on the hanger
  - hang up the skirt
initial_state: flat
scene:
  hanger: {position: [0.0, 0.42, 0.55], yaw_deg: 0, length: 0.8, radius: 0.01}
success:
  criterion: hang
  clearance: 0.005
  settle_time: 2.0
example_plan:
  - grasp: [left hem, right hem]
  - moveto: [hanger]
  - release: []
