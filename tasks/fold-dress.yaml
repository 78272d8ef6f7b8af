# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-dress
family: fold
garment: dress
split: unseen
description: Fold a flat dress in half lengthwise, its left side onto the right side.
instructions:
  - fold the dress in half from left to right
  - fold the dress lengthwise
  - fold the sundress in half
initial_state: flat
success:
  criterion: fold
  folds:
    - through: [collar, hem middle]
      moving: left hem
example_plan:
  - grasp: [left shoulder, left hem]
  - moveto: [right shoulder, right hem]
  - release: []
