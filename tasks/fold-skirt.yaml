# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-skirt
family: fold
garment: skirt
split: unseen
description: Fold a flat skirt in half, left side onto the right side.
instructions:
  - fold the skirt in half from left to right
  - fold the skirt
initial_state: flat
success:
  criterion: fold
  folds:
    - through: [waist middle, hem middle]
      moving: left hem
example_plan:
  - grasp: [left waist, left hem]
  - moveto: [right waist, right hem]
  - release: []
