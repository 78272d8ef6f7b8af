# Blind planner cases, batch 2, DEV split (may be used to improve the rules).
# Written by a blind tester (helper session) from README.md and docs/planning.md only: no code, tests,
# task files, planner runs or git history were looked at. Expected plans are derived from the documented
# conventions, worked examples and nominal sizes (towel 0.36 x 0.36 m). Date 2026-12-16.
# Never changed after scoring.
#
# Notes on derivations that the docs only imply:
# - place (towel): the template grasps "top left" and "top right" (implied by the documented
#   "fold the towel and put it in the box" -> grasp("top middle", "top right")).
# - hang (T-shirt): the template grasps "left hem" and "right hem" (implied by the documented hidden
#   substitution "left hem" -> "left armpit" when hanging a T-shirt); "right hem" by symmetry.
# - T-shirt top to bottom is assumed to be the mirror of the documented default (hem onto shoulders).
cases:
  # ---------------- paraphrase ----------------
  - id: b2d-01
    category: paraphrase
    instruction: could you fold the towel in half for me
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\n"
  - id: b2d-02
    category: paraphrase
    instruction: fold the t-shirt please
    garment: tshirt
    expected: "grasp(\"left hem\", \"right hem\")\nmoveto(\"left shoulder\", \"right shoulder\")\nrelease()\n"
  - id: b2d-03
    category: paraphrase
    instruction: grab the towel and fold it over from the left side to the right side
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\n"
  - id: b2d-04
    category: paraphrase
    instruction: can u fold up the skirt
    garment: skirt
    # ambiguous: "fold up" is read as the phrasal verb (no direction given), so the default
    # single fold (skirt borrows the towel's left onto right) applies, not bottom to top.
    expected: "grasp(\"left waist\", \"left hem\")\nmoveto(\"right waist\", \"right hem\")\nrelease()\n"
  - id: b2d-05
    category: paraphrase
    instruction: I need these trousers folded in half
    garment: trousers
    expected: "grasp(\"left waist\", \"left leg outer\")\nmoveto(\"right waist\", \"right leg outer\")\nrelease()\n"
  - id: b2d-06
    category: paraphrase
    instruction: take the towel and fold it in half top to bottom
    garment: towel
    expected: "grasp(\"top left\", \"top right\")\nmoveto(\"bottom left\", \"bottom right\")\nrelease()\n"

  # ---------------- typo ----------------
  - id: b2d-07
    category: typo
    instruction: fold the towle in half
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\n"
  - id: b2d-08
    category: typo
    instruction: fold the tshrit in half
    garment: tshirt
    expected: "grasp(\"left hem\", \"right hem\")\nmoveto(\"left shoulder\", \"right shoulder\")\nrelease()\n"
  - id: b2d-09
    category: typo
    instruction: fodl the towel from top to bottom
    garment: towel
    expected: "grasp(\"top left\", \"top right\")\nmoveto(\"bottom left\", \"bottom right\")\nrelease()\n"
  - id: b2d-10
    category: typo
    instruction: fold the trousres from left to right
    garment: trousers
    expected: "grasp(\"left waist\", \"left leg outer\")\nmoveto(\"right waist\", \"right leg outer\")\nrelease()\n"
  - id: b2d-11
    category: typo
    instruction: fold the towel in half form right to left
    garment: towel
    expected: "grasp(\"top right\", \"bottom right\")\nmoveto(\"top left\", \"bottom left\")\nrelease()\n"
  - id: b2d-12
    category: typo
    instruction: fold the towel in thrids
    garment: towel
    # letter fold: left third over (edge to 2/3), then the right side onto it (edge to 1/3)
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(between(\"top left\", \"top right\", 0.667), between(\"bottom left\", \"bottom right\", 0.667))\nrelease()\ngrasp(\"top right\", \"bottom right\")\nmoveto(between(\"top right\", \"top left\", 0.667), between(\"bottom right\", \"bottom left\", 0.667))\nrelease()\n"

  # ---------------- synonym ----------------
  - id: b2d-13
    category: synonym
    instruction: fold the tee in half
    garment: tshirt
    expected: "grasp(\"left hem\", \"right hem\")\nmoveto(\"left shoulder\", \"right shoulder\")\nrelease()\n"
  - id: b2d-14
    category: synonym
    instruction: fold the jeans
    garment: trousers
    expected: "grasp(\"left waist\", \"left leg outer\")\nmoveto(\"right waist\", \"right leg outer\")\nrelease()\n"
  - id: b2d-15
    category: synonym
    instruction: fold the hand towel from top to bottom
    garment: towel
    expected: "grasp(\"top left\", \"top right\")\nmoveto(\"bottom left\", \"bottom right\")\nrelease()\n"
  - id: b2d-16
    category: synonym
    instruction: crease the washcloth in half from left to right
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\n"
  - id: b2d-17
    category: synonym
    instruction: fold the slacks in half from the bottom up
    garment: trousers
    expected: "grasp(\"left leg outer\", \"right leg outer\")\nmoveto(\"left waist\", \"right waist\")\nrelease()\n"
  - id: b2d-18
    category: synonym
    instruction: fold the miniskirt in half
    garment: skirt
    expected: "grasp(\"left waist\", \"left hem\")\nmoveto(\"right waist\", \"right hem\")\nrelease()\n"

  # ---------------- direction ----------------
  - id: b2d-19
    category: direction
    instruction: fold the towel from the bottom up
    garment: towel
    expected: "grasp(\"bottom left\", \"bottom right\")\nmoveto(\"top left\", \"top right\")\nrelease()\n"
  - id: b2d-20
    category: direction
    instruction: fold the right half of the towel over onto the left half
    garment: towel
    expected: "grasp(\"top right\", \"bottom right\")\nmoveto(\"top left\", \"bottom left\")\nrelease()\n"
  - id: b2d-21
    category: direction
    instruction: fold the towel diagonally
    garment: towel
    expected: "grasp(\"top left\")\nmoveto(across(\"top left\", \"top right\", \"bottom left\"))\nrelease()\n"
  - id: b2d-22
    category: direction
    instruction: fold the tee from the neck down to the hem
    garment: tshirt
    # ambiguous: docs state only the bottom-to-top case (hem onto shoulders); top to bottom is
    # taken as its mirror (shoulders grasped, laid onto the hem points).
    expected: "grasp(\"left shoulder\", \"right shoulder\")\nmoveto(\"left hem\", \"right hem\")\nrelease()\n"
  - id: b2d-23
    category: direction
    instruction: fold the pants right over left
    garment: trousers
    expected: "grasp(\"right waist\", \"right leg outer\")\nmoveto(\"left waist\", \"left leg outer\")\nrelease()\n"
  - id: b2d-24
    category: direction
    instruction: fold the towel over from left to right
    garment: towel
    hidden: ["bottom left"]
    expected: "grasp(\"top left\", \"left middle\")\nmoveto(\"top right\", \"right middle\")\nrelease()\n"

  # ---------------- count ----------------
  - id: b2d-25
    category: count
    instruction: fold the towel twice
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\ngrasp(\"bottom middle\", \"bottom right\")\nmoveto(\"top middle\", \"top right\")\nrelease()\n"
  - id: b2d-26
    category: count
    instruction: fold the towel in quarters
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\ngrasp(\"top middle\", \"bottom middle\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\n"
  - id: b2d-27
    category: count
    instruction: fold the towel in half and then in half again
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\ngrasp(\"bottom middle\", \"bottom right\")\nmoveto(\"top middle\", \"top right\")\nrelease()\n"
  - id: b2d-28
    category: count
    instruction: fold the towel three times
    garment: towel
    # left to right, bottom to top, left to right: the quarter left after two folds has its left
    # edge at "top middle"/"center", which land on "top right"/"right middle"
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\ngrasp(\"bottom middle\", \"bottom right\")\nmoveto(\"top middle\", \"top right\")\nrelease()\ngrasp(\"top middle\", \"center\")\nmoveto(\"top right\", \"right middle\")\nrelease()\n"
  - id: b2d-29
    category: count
    instruction: fold the towel twice from top to bottom
    garment: towel
    expected: "grasp(\"top left\", \"top right\")\nmoveto(\"bottom left\", \"bottom right\")\nrelease()\ngrasp(\"left middle\", \"right middle\")\nmoveto(\"bottom left\", \"bottom right\")\nrelease()\n"

  # ---------------- position ----------------
  - id: b2d-30
    category: position
    instruction: fold a third of the towel over from the left
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(between(\"top left\", \"top right\", 0.667), between(\"bottom left\", \"bottom right\", 0.667))\nrelease()\n"
  - id: b2d-31
    category: position
    instruction: fold the right edge of the towel in to the center
    garment: towel
    expected: "grasp(\"top right\", \"bottom right\")\nmoveto(\"top middle\", \"bottom middle\")\nrelease()\n"
  - id: b2d-32
    category: position
    instruction: fold the towel top to bottom but leave 5 cm
    garment: towel
    expected: "grasp(\"top left\", \"top right\")\nmoveto(between(\"top left\", \"bottom left\", 0.861), between(\"top right\", \"bottom right\", 0.861))\nrelease()\n"
  - id: b2d-33
    category: position
    instruction: fold the towel from left to right, stopping 7 cm short of the edge
    garment: towel
    # edge lands at 36 - 7 = 29 cm of 36: 0.806
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(between(\"top left\", \"top right\", 0.806), between(\"bottom left\", \"bottom right\", 0.806))\nrelease()\n"
  - id: b2d-34
    category: position
    instruction: fold the towel 6 cm over from the top edge
    garment: towel
    # "fold N cm over": the edge lands at low + 2 x 6 cm = 12 cm of 36 from the top: 0.333
    expected: "grasp(\"top left\", \"top right\")\nmoveto(between(\"top left\", \"bottom left\", 0.333), between(\"top right\", \"bottom right\", 0.333))\nrelease()\n"
  - id: b2d-35
    category: position
    instruction: fold the top left corner of the towel in to the middle
    garment: towel
    expected: "grasp(\"top left\")\nmoveto(\"center\")\nrelease()\n"

  # ---------------- receptacle ----------------
  - id: b2d-36
    category: receptacle
    instruction: put the towel in the box
    garment: towel
    # ambiguous: the place example's steps are not printed in the docs; grasping the two top
    # corners is implied by the documented fold-then-box case (see header).
    expected: "grasp(\"top left\", \"top right\")\nmoveto(box)\nrelease()\n"
  - id: b2d-37
    category: receptacle
    instruction: fold the towel in half and pack it in the box
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\ngrasp(\"top middle\", \"top right\")\nmoveto(box)\nrelease()\n"
  - id: b2d-38
    category: receptacle
    instruction: drape the t-shirt over the hanger bar
    garment: tshirt
    # ambiguous: the hang example's steps are not printed in the docs; hem grasp inferred (see header).
    expected: "grasp(\"left hem\", \"right hem\")\nmoveto(hanger)\nrelease()\n"
  - id: b2d-39
    category: receptacle
    instruction: hang the tee up on the hanger
    garment: tshirt
    hidden: ["left hem"]
    # documented substitution: hidden "left hem" -> "left armpit" when hanging a T-shirt
    expected: "grasp(\"left armpit\", \"right hem\")\nmoveto(hanger)\nrelease()\n"
  - id: b2d-40
    category: receptacle
    instruction: fold the towel from top to bottom, then put it away in the box
    garment: towel
    # after the top-to-bottom fold "top left"/"top right" are folded away: nearest corners of the
    # folded cloth are "left middle"/"right middle"
    expected: "grasp(\"top left\", \"top right\")\nmoveto(\"bottom left\", \"bottom right\")\nrelease()\ngrasp(\"left middle\", \"right middle\")\nmoveto(box)\nrelease()\n"

  # ---------------- refusal ----------------
  - id: b2d-41
    category: refusal
    instruction: iron the shirt
    expected: null
    refusal_mentions: iron
  - id: b2d-42
    category: refusal
    instruction: wash the towel please
    expected: null
    refusal_mentions: wash
  - id: b2d-43
    category: refusal
    instruction: fold the socks
    expected: null
    refusal_mentions: sock
  - id: b2d-44
    category: refusal
    instruction: fold two thirds of the towel over to the right
    expected: null
  - id: b2d-45
    category: refusal
    instruction: fold the towel and the t-shirt
    expected: null
  - id: b2d-46
    category: refusal
    instruction: roll the towel up
    expected: null
    refusal_mentions: roll
  # b2d-47 expected a refusal until the dress card (issue 18, 2026-12-17); now the dress's half fold, its hem over
  # the waist (the waist line halves the dress's length).
  - id: b2d-47
    category: refusal
    instruction: fold the dress in half
    garment: dress
    expected: "grasp(\"left hem\", \"right hem\")\nmoveto(across(\"left hem\", \"left waist\", \"right waist\"), across(\"right hem\", \"left waist\", \"right waist\"))\nrelease()\n"
