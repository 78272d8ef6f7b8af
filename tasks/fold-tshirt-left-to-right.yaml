# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-tshirt-left-to-right
family: fold
garment: tshirt
split: unseen
requirement: direction
description: Fold the T-shirt in half, the left side (with its sleeve) onto the right side.
instructions:
  - fold the T-shirt in half from left to right
  - fold the left half of the T-shirt over the right half
  - fold the shirt from left to right
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [collar, center]
      moving: left hem
example_plan:
  - grasp: [left shoulder, left hem]
  - moveto: [right shoulder, right hem]
  - release: []
