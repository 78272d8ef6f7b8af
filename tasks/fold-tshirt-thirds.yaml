# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-tshirt-thirds
family: fold
garment: tshirt
split: unseen
requirement: times
description: Fold the T-shirt in thirds, the left third over the middle, then the right third over it.
instructions:
  - fold the T-shirt in thirds
  - fold the T-shirt into thirds from the sides
  - fold both sides of the T-shirt in by a third
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [{between: [left shoulder, right shoulder, 0.3333]}, {between: [left hem, right hem, 0.3333]}]
      moving: left hem
    - through: [{between: [left shoulder, right shoulder, 0.6667]}, {between: [left hem, right hem, 0.6667]}]
      moving: right hem
example_plan:
  - grasp: [left shoulder, left hem]
  - moveto: [{between: [left shoulder, right shoulder, 0.6667]}, {between: [left hem, right hem, 0.6667]}]
  - release: []
  - grasp: [right shoulder, right hem]
  - moveto: [{between: [left shoulder, right shoulder, 0.3333]}, {between: [left hem, right hem, 0.3333]}]
  - release: []
