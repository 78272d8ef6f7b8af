# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-towel-third
family: fold
garment: towel
split: unseen
requirement: position
description: Fold the left third of the towel over the middle.
instructions:
  - fold the left third of the towel over
  - fold the towel from left to right to a third of its width
  - fold a third of the towel from the left
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [{between: [top left, top right, 0.3333]}, {between: [bottom left, bottom right, 0.3333]}]
      moving: left middle
example_plan:
  - grasp: [top left, bottom left]
  - moveto: [{between: [top left, top right, 0.6667]}, {between: [bottom left, bottom right, 0.6667]}]
  - release: []
