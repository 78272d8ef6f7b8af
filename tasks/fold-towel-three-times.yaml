# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-towel-three-times
family: fold
garment: towel
split: unseen
requirement: times
description: Fold the towel in half three times, left to right, bottom to top, then left to right again.
instructions:
  - fold the towel three times
  - fold the towel in half three times
  - fold the towel in eighths
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [top middle, bottom middle]
      moving: left middle
    - through: [center, right middle]
      moving: bottom right
    - through: [{between: [center, right middle, 0.5]}, {between: [top middle, top right, 0.5]}]
      moving: center
example_plan:
  - grasp: [top left, bottom left]
  - moveto: [top right, bottom right]
  - release: []
  - grasp: [bottom middle, bottom right]
  - moveto: [top middle, top right]
  - release: []
  - grasp: [center, top middle]
  - moveto: [right middle, top right]
  - release: []
