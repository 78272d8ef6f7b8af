# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-towel-diagonal
family: fold
garment: towel
split: unseen
requirement: direction
description: Fold the towel along its diagonal, top left corner onto the bottom right corner.
instructions:
  - fold the towel diagonally from the top left corner to the bottom right corner
  - fold the towel along the diagonal
  - fold the top left corner of the towel onto the bottom right corner
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [top right, bottom left]
      moving: top left
example_plan:
  - grasp: [top left]
  - moveto: [bottom right]
  - release: []
