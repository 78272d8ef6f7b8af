# yaml-language-server: $schema=../docs/schema/task.schema.json
id: hang-towel
family: hang
garment: towel
split: seen
description: Lift the towel by two points, carry it over the hanger bar and let it drape.
instructions:
  - hang the towel on the hanger
  - put the towel on the hanger
  - hang up the towel
initial_state: flat
scene:
  hanger: {position: [0.0, 0.42, 0.55], yaw_deg: 0, length: 0.8, radius: 0.01}
success:
  criterion: hang
  clearance: 0.005
  settle_time: 2.0
example_plan:
  - grasp: [top left, top right]
  - moveto: [hanger]
  - release: []
