# yaml-language-server: $schema=../docs/schema/task.schema.json
id: fold-towel-margin
family: fold
garment: towel
split: unseen
requirement: position
description: Fold the towel from top to bottom, the top edge landing 5 cm short of the bottom edge.
instructions:
  - fold the towel from top to bottom leaving a 5 cm margin
  - fold the towel down, leaving 5 cm of the bottom uncovered
  - fold the top of the towel down but leave 5 cm at the bottom
initial_state: flat
success:
  criterion: fold
  symmetric: false
  folds:
    - through: [left middle, right middle]
      moving: top middle
      shift: 0.025
example_plan:
  - grasp: [top left, top right]
  - moveto: [{between: [bottom left, top left, 0.14]}, {between: [bottom right, top right, 0.14]}]
  - release: []
