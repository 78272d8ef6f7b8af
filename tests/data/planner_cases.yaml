# Instruction/plan pairs for the embedded planner's accuracy (benchmarks/planner_accuracy.py).
# Written by hand, held apart from the task files: no instruction here is a task phrasing
# (tests/test_planning_cases.py checks it). expected: the plan's steps in the text form; null when
# the planner must refuse. hidden: keypoints covered in a nominal 224 px detection (the case then
# runs with keypoints). Geometry conventions: docs/planning.md.
cases:
  - id: paraphrase-01
    category: paraphrase
    instruction: fold the towel neatly
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
  - id: paraphrase-02
    category: paraphrase
    instruction: please fold the towel
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
  - id: paraphrase-03
    category: paraphrase
    instruction: fold the towel in two
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
  - id: paraphrase-04
    category: paraphrase
    instruction: fold the cloth in half
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
  - id: paraphrase-05
    category: paraphrase
    instruction: fold the napkin
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
  - id: paraphrase-06
    category: paraphrase
    instruction: fold the towel over from the left onto the right
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
  - id: paraphrase-07
    category: paraphrase
    instruction: fold the left side of the towel onto the right side
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
  - id: paraphrase-08
    category: paraphrase
    instruction: bring the left edge of the towel over to the right edge
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
  - id: paraphrase-09
    category: paraphrase
    instruction: double the towel over from left to right
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
  - id: paraphrase-10
    category: paraphrase
    instruction: fold the towel left to right
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
  - id: paraphrase-11
    category: paraphrase
    instruction: fold the towel so the left edge meets the right edge
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
  - id: paraphrase-12
    category: paraphrase
    instruction: fold the towel in half lengthwise
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
  - id: direction-01
    category: direction
    instruction: fold the towel from right to left
    garment: towel
    expected: |
      grasp("top right", "bottom right")
      moveto("top left", "bottom left")
      release()
  - id: direction-02
    category: direction
    instruction: fold the right edge of the towel onto the left edge
    garment: towel
    expected: |
      grasp("top right", "bottom right")
      moveto("top left", "bottom left")
      release()
  - id: direction-03
    category: direction
    instruction: fold the towel in half, right over left
    garment: towel
    expected: |
      grasp("top right", "bottom right")
      moveto("top left", "bottom left")
      release()
  - id: direction-04
    category: direction
    instruction: fold the towel top to bottom
    garment: towel
    expected: |
      grasp("top left", "top right")
      moveto("bottom left", "bottom right")
      release()
  - id: direction-05
    category: direction
    instruction: fold the top half of the towel down
    garment: towel
    expected: |
      grasp("top left", "top right")
      moveto("bottom left", "bottom right")
      release()
  - id: direction-06
    category: direction
    instruction: fold the towel in half from the top edge to the bottom edge
    garment: towel
    expected: |
      grasp("top left", "top right")
      moveto("bottom left", "bottom right")
      release()
  - id: direction-07
    category: direction
    instruction: fold the towel from the bottom up
    garment: towel
    expected: |
      grasp("bottom left", "bottom right")
      moveto("top left", "top right")
      release()
  - id: direction-08
    category: direction
    instruction: fold the lower half of the towel up over the upper half
    garment: towel
    expected: |
      grasp("bottom left", "bottom right")
      moveto("top left", "top right")
      release()
  - id: direction-09
    category: direction
    instruction: fold the towel upwards
    garment: towel
    expected: |
      grasp("bottom left", "bottom right")
      moveto("top left", "top right")
      release()
  - id: direction-10
    category: direction
    instruction: fold the towel diagonally from top right to bottom left
    garment: towel
    # a diagonal fold runs along the diagonal (issue 12): the corner lands at its mirror image across it
    expected: |
      grasp("top right")
      moveto(across("top right", "top left", "bottom right"))
      release()
  - id: direction-11
    category: direction
    instruction: fold the towel into a triangle
    garment: towel
    expected: |
      grasp("top left")
      moveto(across("top left", "top right", "bottom left"))
      release()
  - id: direction-12
    category: direction
    instruction: fold the towel corner to corner
    garment: towel
    expected: |
      grasp("top left")
      moveto(across("top left", "top right", "bottom left"))
      release()
  - id: corner-01
    category: corner
    instruction: fold the bottom left corner of the towel onto the top right corner
    garment: towel
    expected: |
      grasp("bottom left")
      moveto("top right")
      release()
  - id: corner-02
    category: corner
    instruction: fold the towel in half diagonally, bottom right corner onto top left corner
    garment: towel
    expected: |
      grasp("bottom right")
      moveto(across("bottom right", "top right", "bottom left"))
      release()
  - id: corner-03
    category: corner
    instruction: fold the top left corner of the towel to the center
    garment: towel
    expected: |
      grasp("top left")
      moveto("center")
      release()
  - id: corner-04
    category: corner
    instruction: fold the bottom right corner of the towel onto the middle
    garment: towel
    expected: |
      grasp("bottom right")
      moveto("center")
      release()
  - id: corner-05
    category: corner
    instruction: fold the top right corner of the towel to the bottom right corner
    garment: towel
    expected: |
      grasp("top right")
      moveto("bottom right")
      release()
  - id: position-01
    category: position
    instruction: fold a third of the towel over from the right
    garment: towel
    expected: |
      grasp("top right", "bottom right")
      moveto(between("top left", "top right", 0.333), between("bottom left", "bottom right", 0.333))
      release()
  - id: position-02
    category: position
    instruction: fold the top third of the towel down
    garment: towel
    expected: |
      grasp("top left", "top right")
      moveto(between("top left", "bottom left", 0.667), between("top right", "bottom right", 0.667))
      release()
  - id: position-03
    category: position
    instruction: fold the bottom edge of the towel up to the middle
    garment: towel
    expected: |
      grasp("bottom left", "bottom right")
      moveto("left middle", "right middle")
      release()
  - id: position-04
    category: position
    instruction: fold the right edge of the towel to the center line
    garment: towel
    expected: |
      grasp("top right", "bottom right")
      moveto("top middle", "bottom middle")
      release()
  - id: position-05
    category: position
    instruction: fold the towel from left to right, leaving 3 cm uncovered
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto(between("top left", "top right", 0.917), between("bottom left", "bottom right", 0.917))
      release()
  - id: position-06
    category: position
    instruction: fold the top of the towel down, leaving 10 cm
    garment: towel
    expected: |
      grasp("top left", "top right")
      moveto(between("top left", "bottom left", 0.722), between("top right", "bottom right", 0.722))
      release()
  - id: position-07
    category: position
    instruction: fold 6 cm of the left edge of the towel over
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto(between("top left", "top right", 0.333), between("bottom left", "bottom right", 0.333))
      release()
  - id: position-08
    category: position
    instruction: fold the towel from the left three quarters of the way across
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto(between("top left", "top right", 0.75), between("bottom left", "bottom right", 0.75))
      release()
  - id: position-09
    category: position
    instruction: fold the left quarter of the towel over to the right
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top middle", "bottom middle")
      release()
  - id: position-10
    category: position
    instruction: fold the bottom quarter of the towel up
    garment: towel
    expected: |
      grasp("bottom left", "bottom right")
      moveto("left middle", "right middle")
      release()
  - id: position-11
    category: position
    instruction: fold the towel halfway across from the right
    garment: towel
    expected: |
      grasp("top right", "bottom right")
      moveto("top middle", "bottom middle")
      release()
  - id: position-12
    category: position
    instruction: fold the towel from top to bottom, stopping 5 cm short of the bottom edge
    garment: towel
    expected: |
      grasp("top left", "top right")
      moveto(between("top left", "bottom left", 0.861), between("top right", "bottom right", 0.861))
      release()
  - id: position-13
    category: position
    instruction: fold the left edge of the towel a third of the way over
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto(between("top left", "top right", 0.333), between("bottom left", "bottom right", 0.333))
      release()
  - id: times-01
    category: times
    instruction: fold the towel in half two times
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
      grasp("bottom middle", "bottom right")
      moveto("top middle", "top right")
      release()
  - id: times-02
    category: times
    instruction: fold the towel in half, then fold it in half again
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
      grasp("bottom middle", "bottom right")
      moveto("top middle", "top right")
      release()
  - id: times-03
    category: times
    instruction: fold the towel into quarters
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
      grasp("top middle", "bottom middle")
      moveto("top right", "bottom right")
      release()
  - id: times-04
    category: times
    instruction: fold the towel in fourths
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
      grasp("top middle", "bottom middle")
      moveto("top right", "bottom right")
      release()
  - id: times-05
    category: times
    instruction: fold the towel three times in half
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
      grasp("bottom middle", "bottom right")
      moveto("top middle", "top right")
      release()
      grasp("top middle", "center")
      moveto("top right", "right middle")
      release()
  - id: times-06
    category: times
    instruction: trifold the towel
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto(between("top left", "top right", 0.667), between("bottom left", "bottom right", 0.667))
      release()
      grasp("top right", "bottom right")
      moveto(between("top left", "top right", 0.333), between("bottom left", "bottom right", 0.333))
      release()
  - id: times-07
    category: times
    instruction: fold the towel into thirds like a letter
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto(between("top left", "top right", 0.667), between("bottom left", "bottom right", 0.667))
      release()
      grasp("top right", "bottom right")
      moveto(between("top left", "top right", 0.333), between("bottom left", "bottom right", 0.333))
      release()
  - id: times-08
    category: times
    instruction: fold the towel twice from top to bottom
    garment: towel
    expected: |
      grasp("top left", "top right")
      moveto("bottom left", "bottom right")
      release()
      grasp("left middle", "right middle")
      moveto("bottom left", "bottom right")
      release()
  - id: times-09
    category: times
    instruction: fold the towel from right to left twice
    garment: towel
    expected: |
      grasp("top right", "bottom right")
      moveto("top left", "bottom left")
      release()
      grasp("top middle", "bottom middle")
      moveto("top left", "bottom left")
      release()
  - id: times-10
    category: times
    instruction: fold both sides of the towel to the middle
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top middle", "bottom middle")
      release()
      grasp("top right", "bottom right")
      moveto("top middle", "bottom middle")
      release()
  - id: times-11
    category: times
    instruction: fold the towel in thirds from top to bottom
    garment: towel
    expected: |
      grasp("top left", "top right")
      moveto(between("top left", "bottom left", 0.667), between("top right", "bottom right", 0.667))
      release()
      grasp("bottom left", "bottom right")
      moveto(between("top left", "bottom left", 0.333), between("top right", "bottom right", 0.333))
      release()
  - id: sequence-01
    category: sequence
    instruction: fold the towel from left to right and then from bottom to top
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
      grasp("bottom middle", "bottom right")
      moveto("top middle", "top right")
      release()
  - id: sequence-02
    category: sequence
    instruction: fold the towel from left to right, then from top to bottom
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
      grasp("top middle", "top right")
      moveto("bottom middle", "bottom right")
      release()
  - id: sequence-03
    category: sequence
    instruction: fold the towel in half and put it in the box
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
      grasp("top middle", "top right")
      moveto(box)
      release()
  - id: sequence-04
    category: sequence
    instruction: fold the towel and then hang it on the hanger
    garment: towel
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
      grasp("top middle", "top right")
      moveto(hanger)
      release()
  - id: paraphrase-13
    category: paraphrase
    instruction: fold the tee shirt
    garment: tshirt
    expected: |
      grasp("left hem", "right hem")
      moveto("left shoulder", "right shoulder")
      release()
  - id: paraphrase-14
    category: paraphrase
    instruction: fold the shirt neatly in half
    garment: tshirt
    expected: |
      grasp("left hem", "right hem")
      moveto("left shoulder", "right shoulder")
      release()
  - id: direction-13
    category: direction
    instruction: fold the T-shirt from the hem to the collar
    garment: tshirt
    expected: |
      grasp("left hem", "right hem")
      moveto("left shoulder", "right shoulder")
      release()
  - id: direction-14
    category: direction
    instruction: fold the bottom of the T-shirt up to the shoulders
    garment: tshirt
    expected: |
      grasp("left hem", "right hem")
      moveto("left shoulder", "right shoulder")
      release()
  - id: direction-15
    category: direction
    instruction: fold the T-shirt from top to bottom
    garment: tshirt
    expected: |
      grasp("left shoulder", "right shoulder")
      moveto("left hem", "right hem")
      release()
  - id: direction-16
    category: direction
    instruction: fold the T-shirt from right to left
    garment: tshirt
    expected: |
      grasp("right shoulder", "right hem")
      moveto("left shoulder", "left hem")
      release()
  - id: direction-17
    category: direction
    instruction: fold the left side of the tee over the right side
    garment: tshirt
    expected: |
      grasp("left shoulder", "left hem")
      moveto("right shoulder", "right hem")
      release()
  - id: sleeves-01
    category: sleeves
    instruction: fold the sleeves of the T-shirt in
    garment: tshirt
    expected: |
      grasp("left sleeve")
      moveto(between("left sleeve", "right sleeve", 0.56))
      release()
      grasp("right sleeve")
      moveto(between("left sleeve", "right sleeve", 0.44))
      release()
  - id: sleeves-02
    category: sleeves
    instruction: tuck in the left sleeve of the T-shirt
    garment: tshirt
    expected: |
      grasp("left sleeve")
      moveto(between("left sleeve", "right sleeve", 0.56))
      release()
  - id: sleeves-03
    category: sleeves
    instruction: fold the sleeves in, then fold the T-shirt in half from the bottom up
    garment: tshirt
    expected: |
      grasp("left sleeve")
      moveto(between("left sleeve", "right sleeve", 0.56))
      release()
      grasp("right sleeve")
      moveto(between("left sleeve", "right sleeve", 0.44))
      release()
      grasp("left hem", "right hem")
      moveto("left shoulder", "right shoulder")
      release()
  - id: times-12
    category: times
    instruction: fold the T-shirt in half two times
    garment: tshirt
    expected: |
      grasp("left shoulder", "left hem")
      moveto("right shoulder", "right hem")
      release()
      grasp(between("left hem", "right hem", 0.5), "right hem")
      moveto(between("left shoulder", "right shoulder", 0.5), "right shoulder")
      release()
  - id: times-13
    category: times
    instruction: fold the T-shirt into thirds
    garment: tshirt
    expected: |
      grasp("left shoulder", "left hem")
      moveto(between("left shoulder", "right shoulder", 0.667), between("left hem", "right hem", 0.667))
      release()
      grasp("right shoulder", "right hem")
      moveto(between("left shoulder", "right shoulder", 0.333), between("left hem", "right hem", 0.333))
      release()
  - id: corner-06
    category: corner
    instruction: fold the left sleeve of the T-shirt onto the right sleeve
    garment: tshirt
    expected: |
      grasp("left sleeve")
      moveto("right sleeve")
      release()
  - id: paraphrase-15
    category: paraphrase
    instruction: fold the pants
    garment: trousers
    expected: |
      grasp("left waist", "left leg outer")
      moveto("right waist", "right leg outer")
      release()
  - id: paraphrase-16
    category: paraphrase
    instruction: fold the jeans in half lengthwise
    garment: trousers
    expected: |
      grasp("left waist", "left leg outer")
      moveto("right waist", "right leg outer")
      release()
  - id: paraphrase-17
    category: paraphrase
    instruction: fold the pants in half from left to right
    garment: trousers
    expected: |
      grasp("left waist", "left leg outer")
      moveto("right waist", "right leg outer")
      release()
  - id: paraphrase-18
    category: paraphrase
    instruction: fold the left leg of the trousers over the right leg
    garment: trousers
    expected: |
      grasp("left waist", "left leg outer")
      moveto("right waist", "right leg outer")
      release()
  - id: direction-18
    category: direction
    instruction: fold the trousers from right to left
    garment: trousers
    expected: |
      grasp("right waist", "right leg outer")
      moveto("left waist", "left leg outer")
      release()
  - id: direction-19
    category: direction
    instruction: fold the trousers from the cuffs up to the waist
    garment: trousers
    expected: |
      grasp("left leg outer", "right leg outer")
      moveto("left waist", "right waist")
      release()
  - id: paraphrase-19
    category: paraphrase
    instruction: fold the skirt up neatly
    garment: skirt
    expected: |
      grasp("left waist", "left hem")
      moveto("right waist", "right hem")
      release()
  - id: paraphrase-20
    category: paraphrase
    instruction: fold the skirt from the left side to the right side
    garment: skirt
    expected: |
      grasp("left waist", "left hem")
      moveto("right waist", "right hem")
      release()
  - id: direction-20
    category: direction
    instruction: fold the skirt from right to left
    garment: skirt
    expected: |
      grasp("right waist", "right hem")
      moveto("left waist", "left hem")
      release()
  - id: direction-21
    category: direction
    instruction: fold the skirt in half from the hem to the waist
    garment: skirt
    expected: |
      grasp("left hem", "right hem")
      moveto("left waist", "right waist")
      release()
  - id: flatten-01
    category: flatten
    instruction: smooth the towel out
    garment: towel
    expected: |
      grasp("top left", "bottom right")
      pull()
      release()
      grasp("top right", "bottom left")
      pull()
      release()
  - id: flatten-02
    category: flatten
    instruction: spread out the crumpled towel
    garment: towel
    expected: |
      grasp("top left", "bottom right")
      pull()
      release()
      grasp("top right", "bottom left")
      pull()
      release()
  - id: flatten-03
    category: flatten
    instruction: tidy the tee shirt
    garment: tshirt
    expected: |
      grasp("left shoulder", "right hem")
      pull()
      release()
      grasp("right shoulder", "left hem")
      pull()
      release()
  - id: flatten-04
    category: flatten
    instruction: flatten out the tee
    garment: tshirt
    expected: |
      grasp("left shoulder", "right hem")
      pull()
      release()
      grasp("right shoulder", "left hem")
      pull()
      release()
  - id: flatten-05
    category: flatten
    instruction: straighten out the skirt
    garment: skirt
    expected: |
      grasp("left waist", "right hem")
      pull()
      release()
      grasp("right waist", "left hem")
      pull()
      release()
  - id: flatten-06
    category: flatten
    instruction: unwrinkle the pants
    garment: trousers
    expected: |
      grasp("left waist", "right leg outer")
      pull()
      release()
      grasp("right waist", "left leg outer")
      pull()
      release()
  - id: flatten-07
    category: flatten
    instruction: lay the jeans flat
    garment: trousers
    expected: |
      grasp("left waist", "right leg outer")
      pull()
      release()
      grasp("right waist", "left leg outer")
      pull()
      release()
  - id: hang-01
    category: hang
    instruction: hang the towel over the rack
    garment: towel
    expected: |
      grasp("top left", "top right")
      moveto(hanger)
      release()
  - id: hang-02
    category: hang
    instruction: drape the towel over the bar
    garment: towel
    expected: |
      grasp("top left", "top right")
      moveto(hanger)
      release()
  - id: hang-03
    category: hang
    instruction: hang the tee on the clothes rack
    garment: tshirt
    expected: |
      grasp("left hem", "right hem")
      moveto(hanger)
      release()
  - id: hang-04
    category: hang
    instruction: put the pants on the hanger
    garment: trousers
    expected: |
      grasp("left leg outer", "right leg outer")
      moveto(hanger)
      release()
  - id: hang-05
    category: hang
    instruction: hang up the jeans
    garment: trousers
    expected: |
      grasp("left leg outer", "right leg outer")
      moveto(hanger)
      release()
  - id: hang-06
    category: hang
    instruction: hang the trousers over the rod
    garment: trousers
    expected: |
      grasp("left leg outer", "right leg outer")
      moveto(hanger)
      release()
  - id: hang-07
    category: hang
    instruction: put the skirt on the clothes rail
    garment: skirt
    expected: |
      grasp("left hem", "right hem")
      moveto(hanger)
      release()
  - id: hang-08
    category: hang
    instruction: hang the skirt up on the rail
    garment: skirt
    expected: |
      grasp("left hem", "right hem")
      moveto(hanger)
      release()
  - id: place-01
    category: place
    instruction: store the towel in the box
    garment: towel
    expected: |
      grasp("top left", "top right")
      moveto(box)
      release()
  - id: place-02
    category: place
    instruction: put the towel away
    garment: towel
    expected: |
      grasp("top left", "top right")
      moveto(box)
      release()
  - id: place-03
    category: place
    instruction: drop the cloth into the bin
    garment: towel
    expected: |
      grasp("top left", "top right")
      moveto(box)
      release()
  - id: place-04
    category: place
    instruction: pack the T-shirt into the box
    garment: tshirt
    expected: |
      grasp("left shoulder", "right shoulder")
      moveto(box)
      release()
  - id: place-05
    category: place
    instruction: put the shirt in the box
    garment: tshirt
    expected: |
      grasp("left shoulder", "right shoulder")
      moveto(box)
      release()
  - id: place-06
    category: place
    instruction: move the trousers into the basket
    garment: trousers
    expected: |
      grasp("left waist", "right waist")
      moveto(box)
      release()
  - id: place-07
    category: place
    instruction: stow the skirt in the container
    garment: skirt
    expected: |
      grasp("left waist", "right waist")
      moveto(box)
      release()
  - id: place-08
    category: place
    instruction: put the skirt into the crate
    garment: skirt
    expected: |
      grasp("left waist", "right waist")
      moveto(box)
      release()
  - id: keypoints-01
    category: keypoints
    instruction: fold this towel
    garment: towel
    hidden: [bottom left]
    expected: |
      grasp("top left", "left middle")
      moveto("top right", "right middle")
      release()
  - id: keypoints-02
    category: keypoints
    instruction: fold the towel over in half
    garment: towel
    hidden: [center, top middle]
    expected: |
      grasp("top left", "bottom left")
      moveto("top right", "bottom right")
      release()
  - id: keypoints-03
    category: keypoints
    instruction: fold the towel from top to bottom
    garment: towel
    hidden: [top right]
    expected: |
      grasp("top left", "top middle")
      moveto("bottom left", "bottom middle")
      release()
  - id: keypoints-04
    category: keypoints
    instruction: hang the T-shirt over the hanger
    garment: tshirt
    hidden: [left hem]
    expected: |
      grasp("left armpit", "right hem")
      moveto(hanger)
      release()
  - id: keypoints-05
    category: keypoints
    instruction: place the towel inside the box
    garment: towel
    hidden: [top left]
    expected: |
      grasp("top middle", "top right")
      moveto(box)
      release()
  - id: keypoints-06
    category: keypoints
    instruction: fold this T-shirt
    garment: tshirt
    hidden: [left shoulder]
    expected: null
  - id: keypoints-07
    category: keypoints
    instruction: fold the towel diagonally
    garment: towel
    hidden: [bottom right]
    # The fold runs along the diagonal through top right and bottom left; the corner's landing needs no
    # keypoint of its own (it was refused while the plan named the hidden corner as the target).
    expected: |
      grasp("top left")
      moveto(across("top left", "top right", "bottom left"))
      release()
  - id: refuse-01
    category: refuse
    instruction: iron the T-shirt
    expected: null
  - id: refuse-02
    category: refuse
    instruction: wash the towel
    expected: null
  - id: refuse-03
    category: refuse
    instruction: fold the sweater
    expected: null
  - id: refuse-04
    category: refuse
    instruction: make the towel nice
    expected: null
  - id: refuse-05
    category: refuse
    instruction: fold two thirds of the towel over
    expected: null
  - id: refuse-06
    category: refuse
    instruction: cut the skirt in half
    expected: null
  - id: refuse-07
    category: refuse
    instruction: fold the towel and the shirt
    expected: null
  - id: refuse-08
    category: refuse
    instruction: roll up the towel
    expected: null
