# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-tshirt-storage
family: fold
garment: tshirt
split: unseen
# A storage fold, as people fold a T-shirt for a drawer: each sleeve folded in over the body along the
# line of its shoulder and hem, then the shirt in half from the hem up. Three folds, three layers at most.
description: Fold both sleeves in over the body, then fold the T-shirt in half from bottom to top.
instructions:
  - fold the sleeves in, then fold the T-shirt in half from bottom to top
  - fold both sleeves in and then fold the shirt in half from the bottom up
  - fold the sleeves of the T-shirt in, then fold it in half upward
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [left shoulder, left hem]
      moving: left sleeve
    - through: [right shoulder, right hem]
      moving: right sleeve
    - through: [{between: [left hem, left shoulder, 0.5]}, {between: [right hem, right shoulder, 0.5]}]
      moving: left hem
example_plan:
  - grasp: [left sleeve]
  - moveto: [{between: [left sleeve, right sleeve, 0.56]}]
  - release: []
  - grasp: [right sleeve]
  - moveto: [{between: [right sleeve, left sleeve, 0.56]}]
  - release: []
  - grasp: [left hem, right hem]
  - moveto: [left shoulder, right shoulder]
  - release: []
