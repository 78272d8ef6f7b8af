# yaml-language-server: $schema=../docs/schema/task.schema.json
id: place-skirt
family: place
garment: skirt
split: seen
description: Carry the skirt into the open box beside the table's work area and lay it flat inside.
instructions:
  - place the skirt in the box
  - put the skirt into the box
  - put away the skirt in the box
initial_state: flat
scene:
  box: {position: [0.85, 0.0], yaw_deg: 0, inner_size: [0.60, 0.55], wall_height: 0.10, wall_thickness: 0.04}
success:
  criterion: place
  min_floor_coverage: 0.5
  max_height: 0.08
example_plan:
  - grasp: [left waist, right waist]
  - moveto: [box]
  - release: []
