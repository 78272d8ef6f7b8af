# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-towel-quarters
family: fold
garment: towel
split: unseen
requirement: times
description: Fold the towel in half from left to right, then fold the doubled left half over again, a quarter-width strip.
instructions:
  - fold the towel in quarters
  - fold the towel into a long strip of quarters
  - fold the towel lengthwise in quarters
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [top middle, bottom middle]
      moving: left middle
    - through: [{between: [top middle, top right, 0.5]}, {between: [bottom middle, bottom right, 0.5]}]
      moving: top middle
example_plan:
  - grasp: [top left, bottom left]
  - moveto: [top right, bottom right]
  - release: []
  - grasp: [top middle, bottom middle]
  - moveto: [top right, bottom right]
  - release: []
