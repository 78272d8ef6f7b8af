# yaml-language-server: $schema=../docs/schema/task.schema.json
id: place-shorts
family: place
garment: shorts
split: unseen
description: Carry the shorts into the open box behind the work area (beyond the image top) and lay them flat inside.
instructions:
  - place the shorts into the box
  - put the shorts into the box
  - put away the shorts in the box
initial_state: flat
scene:
  box: {position: [0.0, 0.62], yaw_deg: 0, inner_size: [0.70, 0.56], wall_height: 0.10, wall_thickness: 0.04}
success:
  criterion: place
  min_floor_coverage: 0.5
  max_height: 0.08
example_plan:
  - grasp: [left waist, right waist]
  - moveto: [box]
  - release: []
