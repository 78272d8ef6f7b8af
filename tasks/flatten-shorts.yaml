# yaml-language-server: $schema=../docs/schema/task.schema.json
id: flatten-shorts
family: flatten
garment: shorts
split: unseen
description: Flatten crumpled shorts by stretching them along both diagonals.
instructions:
  - flatten the crumpled shorts
  - flatten the shorts
  - smooth out the shorts
initial_state: crumpled
success:
  criterion: flatten
  threshold: 0.9
example_plan:
  - grasp: [left waist, right leg outer]
  - pull: []
  - release: []
  - grasp: [right waist, left leg outer]
  - pull: []
  - release: []
