# yaml-language-server: $schema=../docs/schema/task.schema.json
id: hang-dress
family: hang
garment: dress
split: unseen
description: Lift the dress by the shoulders, carry it over the hanger bar and let it drape.
instructions:
  - hang the dress on the hanger
  - put the dress on the hanger
  - hang up the dress
initial_state: flat
scene:
  hanger: {position: [0.0, 0.42, 0.55], yaw_deg: 0, length: 0.8, radius: 0.01}
success:
  criterion: hang
  clearance: 0.005
  settle_time: 2.0
example_plan:
  - grasp: [left shoulder, right shoulder]
  - moveto: [hanger]
  - release: []
