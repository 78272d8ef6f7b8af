# yaml-language-server: $schema=../docs/schema/task.schema.json
id: place-skirt
family: place
garment: skirt
split: seen
description: Carry the skirt into the open box behind the work area (beyond the image top) and lay it flat inside.
instructions:
  - place the skirt in the box
  - put the skirt into the box
  - put away the skirt in the box
initial_state: flat
scene:
  box: {position: [0.0, 0.66], yaw_deg: 0, inner_size: [0.74, 0.65], wall_height: 0.10, wall_thickness: 0.04}
success:
  criterion: place
  min_floor_coverage: 0.5
  max_height: 0.08
example_plan:
  - grasp: [left waist, right waist]
  - moveto: [box]
  - release: []
