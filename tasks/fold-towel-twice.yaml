# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-towel-twice
family: fold
garment: towel
split: unseen
requirement: times
description: Fold the towel in half from left to right, then in half again from bottom to top.
instructions:
  - fold the towel twice
  - fold the towel in half twice
  - fold the towel in half and then in half again
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [top middle, bottom middle]
      moving: left middle
    - through: [center, right middle]
      moving: bottom right
example_plan:
  - grasp: [top left, bottom left]
  - moveto: [top right, bottom right]
  - release: []
  - grasp: [bottom middle, bottom right]
  - moveto: [top middle, top right]
  - release: []
