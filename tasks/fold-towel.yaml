# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-towel
family: fold
garment: towel
split: seen
description: Fold a flat towel in half, left edge onto the right edge.
instructions:
  - fold the towel in half from left to right
  - fold the towel
  - fold the towel in half
initial_state: flat
success:
  criterion: fold
  folds:
    - through: [top middle, bottom middle]
      moving: left middle
example_plan:
  - grasp: [top left, bottom left]
  - moveto: [top right, bottom right]
  - release: []
