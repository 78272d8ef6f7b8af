# yaml-language-server: $schema=../docs/schema/task.schema.json
id: place-dress
family: place
garment: dress
split: unseen
description: Carry the dress into the open box behind the work area (beyond the image top) and lay it flat inside.
instructions:
  - place the dress in the box
  - put the dress into the box
  - put away the dress in the box
initial_state: flat
scene:
  box: {position: [0.0, 0.78], yaw_deg: 0, inner_size: [0.62, 0.78], wall_height: 0.10, wall_thickness: 0.04}
success:
  criterion: place
  min_floor_coverage: 0.5
  max_height: 0.08
example_plan:
  - grasp: [left waist, right waist]
  - moveto: [box]
  - release: []
