# yaml-language-server: $schema=../docs/schema/task.schema.json
id: flatten-dress
family: flatten
garment: dress
split: unseen
description: Flatten a crumpled dress by stretching it along both diagonals.
instructions:
  - flatten the crumpled dress
  - flatten the dress
  - smooth out the dress
initial_state: crumpled
success:
  criterion: flatten
  threshold: 0.9
example_plan:
  - grasp: [left waist, right hem]
  - pull: []
  - release: []
  - grasp: [right waist, left hem]
  - pull: []
  - release: []
