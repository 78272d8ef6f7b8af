# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-towel-right-to-left
family: fold
garment: towel
split: unseen
requirement: direction
description: Fold the towel in half, right edge onto the left edge.
instructions:
  - fold the towel in half from right to left
  - fold the towel from the right to the left
  - fold the right half of the towel over the left half
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [top middle, bottom middle]
      moving: right middle
example_plan:
  - grasp: [top right, bottom right]
  - moveto: [top left, bottom left]
  - release: []
