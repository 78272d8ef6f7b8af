# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-towel-diagonal-other
family: fold
garment: towel
split: unseen
requirement: direction
# Along the diagonal, not corner onto corner (see fold-towel-diagonal.yaml).
description: Fold the towel along its other diagonal, through the top left and bottom right corners, the top right corner folded over toward the bottom left.
instructions:
  - fold the towel diagonally from the top right corner to the bottom left corner
  - fold the towel into a triangle from the top right corner
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [top left, bottom right]
      moving: top right
example_plan:
  - grasp: [top right]
  - moveto: [{across: [top right, top left, bottom right]}]
  - release: []
