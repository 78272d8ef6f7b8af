# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-trousers-storage
family: fold
garment: trousers
split: unseen
# A storage fold for a shelf: one leg laid over the other, then the folded trousers in half from the hems
# up to the waist.
description: Fold the trousers in half from left to right (leg over leg), then in half from bottom to top.
instructions:
  - fold the trousers in half from left to right, then in half from bottom to top
  - fold the trousers leg over leg, then in half from the bottom up
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [crotch, center]
      moving: left leg outer
    - through: [{between: [right leg outer, right waist, 0.5]}, {between: [left leg outer, left waist, 0.5]}]
      moving: right leg outer
example_plan:
  - grasp: [left waist, left leg outer]
  - moveto: [right waist, right leg outer]
  - release: []
  - grasp: [right leg inner, right leg outer]
  - moveto: [{between: [left waist, right waist, 0.667]}, right waist]
  - release: []
