# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-towel-diagonal-other
family: fold
garment: towel
split: unseen
requirement: direction
description: Fold the towel along its other diagonal, top right corner onto the bottom left corner.
instructions:
  - fold the towel diagonally from the top right corner to the bottom left corner
  - fold the top right corner of the towel onto the bottom left corner
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [top left, bottom right]
      moving: top right
example_plan:
  - grasp: [top right]
  - moveto: [bottom left]
  - release: []
