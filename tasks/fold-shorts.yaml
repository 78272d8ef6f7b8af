# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-shorts
family: fold
garment: shorts
split: unseen
description: Fold flat shorts in half, the left leg onto the right leg.
instructions:
  - fold the shorts in half from left to right
  - fold the shorts
  - fold the pair of shorts in half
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
