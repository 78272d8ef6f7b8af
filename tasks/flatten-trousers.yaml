# yaml-language-server: $schema=../docs/schema/task.schema.json
id: flatten-trousers
family: flatten
garment: trousers
split: unseen
description: Flatten a crumpled trousers by stretching it along both diagonals.
instructions:
  - flatten the crumpled trousers
  - flatten the trousers
  - smooth out the trousers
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
