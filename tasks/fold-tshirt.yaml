# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-tshirt
family: fold
garment: tshirt
split: seen
description: Fold a flat T-shirt in half, hem onto the shoulders.
instructions:
  - fold the T-shirt in half from bottom to top
  - fold the T-shirt
  - fold the T-shirt for storage
initial_state: flat
success:
  criterion: fold
  folds:
    - through: [{between: [left hem, left shoulder, 0.5]}, {between: [right hem, right shoulder, 0.5]}]
      moving: center
  symmetric: true
example_plan:
  - grasp: [left hem, right hem]
  - moveto: [left shoulder, right shoulder]
  - release: []
