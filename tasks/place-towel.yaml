# yaml-language-server: $schema=../docs/schema/task.schema.json
id: place-towel
family: place
garment: towel
split: seen
description: Carry the towel into the open box behind the work area (beyond the image top) and lay it flat inside.
instructions:
  - place the towel in the box
  - put the towel into the box
  - put away the towel in the box
initial_state: flat
scene:
  box: {position: [0.0, 0.58], yaw_deg: 0, inner_size: [0.62, 0.58], wall_height: 0.10, wall_thickness: 0.04}
success:
  criterion: place
  min_floor_coverage: 0.5
  max_height: 0.08
example_plan:
  - grasp: [top left, top right]
  - moveto: [box]
  - release: []
