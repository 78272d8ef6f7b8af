# yaml-language-server: $schema=../docs/schema/task.schema.json
id: flatten-tshirt
family: flatten
garment: tshirt
split: seen
description: Flatten a crumpled T-shirt by stretching it along both diagonals.
instructions:
  - flatten the crumpled T-shirt
  - flatten the T-shirt
  - smooth out the T-shirt
initial_state: crumpled
success:
  criterion: flatten
  threshold: 0.9
example_plan:
  - grasp: [left shoulder, right hem]
  - pull: []
  - release: []
  - grasp: [right shoulder, left hem]
  - pull: []
  - release: []
