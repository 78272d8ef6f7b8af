# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-towel-bottom-to-top
family: fold
garment: towel
split: unseen
requirement: direction
description: Fold the towel in half, bottom edge onto the top edge.
instructions:
  - fold the towel in half from bottom to top
  - fold the bottom of the towel up to the top
  - fold the towel upward in half
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [left middle, right middle]
      moving: bottom middle
example_plan:
  - grasp: [bottom left, bottom right]
  - moveto: [top left, top right]
  - release: []
