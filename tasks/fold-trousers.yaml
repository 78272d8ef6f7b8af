# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-trousers
family: fold
garment: trousers
split: unseen
description: Fold flat trousers in half, the left leg onto the right leg.
instructions:
  - fold the trousers in half from left to right
  - fold the trousers
  - fold the pants in half
initial_state: flat
success:
  criterion: fold
  folds:
    - through: [{between: [left waist, right waist, 0.5]}, crotch]
      moving: left leg outer
example_plan:
  - grasp: [left waist, left leg outer]
  - moveto: [right waist, right leg outer]
  - release: []
