# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-towel-diagonal
family: fold
garment: towel
split: unseen
requirement: direction
# Along the diagonal, not corner onto corner: on a towel that is not square, laying the top left corner on
# the bottom right one folds along another line (a perfect corner-onto-corner fold scored 6.2-8.9% here
# on towels of aspect 0.70-0.79). The corner lands at its mirror image across the diagonal.
description: Fold the towel along its diagonal through the top right and bottom left corners, the top left corner folded over toward the bottom right.
instructions:
  - fold the towel diagonally from the top left corner to the bottom right corner
  - fold the towel along the diagonal
  - fold the towel into a triangle from the top left corner
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [top right, bottom left]
      moving: top left
example_plan:
  - grasp: [top left]
  - moveto: [{across: [top left, top right, bottom left]}]
  - release: []
