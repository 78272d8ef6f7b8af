# yaml-language-server: $schema=../docs/schema/task.schema.json
id: place-tshirt
family: place
garment: tshirt
split: unseen
description: Carry the T-shirt into the open box behind the work area (beyond the image top) and lay it flat inside.
instructions:
  - place the T-shirt in the box
  - put the T-shirt into the box
  - put away the T-shirt in the box
initial_state: flat
scene:
  box: {position: [0.0, 0.67], yaw_deg: 0, inner_size: [0.90, 0.68], wall_height: 0.10, wall_thickness: 0.04}
success:
  criterion: place
  min_floor_coverage: 0.5
  max_height: 0.08
example_plan:
  - grasp: [left shoulder, right shoulder]
  - moveto: [box]
  - release: []
