# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-towel-quarter
family: fold
garment: towel
split: unseen
requirement: position
description: Fold the left quarter of the towel over.
instructions:
  - fold the left quarter of the towel over
  - fold a quarter of the towel from the left to the right
  - fold the towel from left to right to a quarter of its width
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [{between: [top left, top right, 0.25]}, {between: [bottom left, bottom right, 0.25]}]
      moving: left middle
example_plan:
  - grasp: [top left, bottom left]
  - moveto: [top middle, bottom middle]
  - release: []
