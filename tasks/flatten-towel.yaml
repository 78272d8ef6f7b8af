# yaml-language-server: $schema=../docs/schema/task.schema.json
id: flatten-towel
family: flatten
garment: towel
split: unseen
description: Flatten a crumpled towel by stretching it along both diagonals.
instructions:
  - flatten the crumpled towel
  - flatten the towel
  - smooth out the towel
initial_state: crumpled
success:
  criterion: flatten
  threshold: 0.9
example_plan:
  - grasp: [top left, bottom right]
  - pull: []
  - release: []
  - grasp: [top right, bottom left]
  - pull: []
  - release: []
