# yaml-language-server: $schema=../docs/schema/task.schema.json
id: flatten-skirt
family: flatten
garment: skirt
split: seen
description: Flatten a crumpled skirt by stretching it along both diagonals.
instructions:
  - flatten the crumpled skirt
  - flatten the skirt
  - smooth out the skirt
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
