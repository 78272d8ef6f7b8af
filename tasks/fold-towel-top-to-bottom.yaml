# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-towel-top-to-bottom
family: fold
garment: towel
split: unseen
requirement: direction
description: Fold the towel in half, top edge onto the bottom edge.
instructions:
  - fold the towel in half from top to bottom
  - fold the top of the towel down to the bottom
  - fold the towel downward in half
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [left middle, right middle]
      moving: top middle
example_plan:
  - grasp: [top left, top right]
  - moveto: [bottom left, bottom right]
  - release: []
