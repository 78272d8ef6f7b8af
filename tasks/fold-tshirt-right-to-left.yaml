# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-tshirt-right-to-left
family: fold
garment: tshirt
split: unseen
requirement: direction
description: Fold the T-shirt in half, the right side (with its sleeve) onto the left side.
instructions:
  - fold the T-shirt in half from right to left
  - fold the right half of the T-shirt over the left half
  - fold the shirt from right to left
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [collar, center]
      moving: right hem
example_plan:
  - grasp: [right shoulder, right hem]
  - moveto: [left shoulder, left hem]
  - release: []
