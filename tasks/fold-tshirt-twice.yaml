# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-tshirt-twice
family: fold
garment: tshirt
split: unseen
requirement: times
description: Fold the T-shirt in half from left to right, then in half from bottom to top.
instructions:
  - fold the T-shirt twice
  - fold the T-shirt in half twice
  - fold the shirt in half and then in half again
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [collar, center]
      moving: left hem
    - through: [{between: [left hem, left shoulder, 0.5]}, {between: [right hem, right shoulder, 0.5]}]
      moving: right hem
example_plan:
  - grasp: [left shoulder, left hem]
  - moveto: [right shoulder, right hem]
  - release: []
  - grasp: [{between: [left hem, right hem, 0.5]}, right hem]
  - moveto: [{between: [left shoulder, right shoulder, 0.5]}, right shoulder]
  - release: []
