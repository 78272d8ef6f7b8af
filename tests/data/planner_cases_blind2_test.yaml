# Blind planner cases, batch 2, TEST split (held out: only for measuring, never for tuning rules).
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
  - id: b2t-01
    category: paraphrase
    instruction: would you fold this towel for me please
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\n"
  - id: b2t-02
    category: paraphrase
    instruction: go ahead and fold the T-shirt in half
    garment: tshirt
    expected: "grasp(\"left hem\", \"right hem\")\nmoveto(\"left shoulder\", \"right shoulder\")\nrelease()\n"
  - id: b2t-03
    category: paraphrase
    instruction: the skirt needs folding in half
    garment: skirt
    expected: "grasp(\"left waist\", \"left hem\")\nmoveto(\"right waist\", \"right hem\")\nrelease()\n"
  - id: b2t-04
    category: paraphrase
    instruction: pick up the trousers and fold them in half
    garment: trousers
    expected: "grasp(\"left waist\", \"left leg outer\")\nmoveto(\"right waist\", \"right leg outer\")\nrelease()\n"
  - id: b2t-05
    category: paraphrase
    instruction: fold over the towel from left to right
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\n"
  - id: b2t-06
    category: paraphrase
    instruction: fold my tshirt from the bottom so the hem meets the shoulders
    garment: tshirt
    expected: "grasp(\"left hem\", \"right hem\")\nmoveto(\"left shoulder\", \"right shoulder\")\nrelease()\n"

  # ---------------- typo ----------------
  - id: b2t-07
    category: typo
    instruction: fold the towl in half
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\n"
  - id: b2t-08
    category: typo
    instruction: plz fold teh t-shirt from left to right
    garment: tshirt
    expected: "grasp(\"left shoulder\", \"left hem\")\nmoveto(\"right shoulder\", \"right hem\")\nrelease()\n"
  - id: b2t-09
    category: typo
    instruction: fold the towel from bottm to top
    garment: towel
    expected: "grasp(\"bottom left\", \"bottom right\")\nmoveto(\"top left\", \"top right\")\nrelease()\n"
  - id: b2t-10
    category: typo
    instruction: fold the skrit in half
    garment: skirt
    expected: "grasp(\"left waist\", \"left hem\")\nmoveto(\"right waist\", \"right hem\")\nrelease()\n"
  - id: b2t-11
    category: typo
    instruction: fold the towel in hlaf twice
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\ngrasp(\"bottom middle\", \"bottom right\")\nmoveto(\"top middle\", \"top right\")\nrelease()\n"
  - id: b2t-12
    category: typo
    instruction: fold the trowsers from the bottom up
    garment: trousers
    expected: "grasp(\"left leg outer\", \"right leg outer\")\nmoveto(\"left waist\", \"right waist\")\nrelease()\n"

  # ---------------- synonym ----------------
  - id: b2t-13
    category: synonym
    instruction: fold the dish cloth in half
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\n"
  - id: b2t-14
    category: synonym
    instruction: fold the pants from left to right
    garment: trousers
    expected: "grasp(\"left waist\", \"left leg outer\")\nmoveto(\"right waist\", \"right leg outer\")\nrelease()\n"
  - id: b2t-15
    category: synonym
    instruction: fold the napkin from the top down
    garment: towel
    expected: "grasp(\"top left\", \"top right\")\nmoveto(\"bottom left\", \"bottom right\")\nrelease()\n"
  - id: b2t-16
    category: synonym
    instruction: crease the tee in half
    garment: tshirt
    expected: "grasp(\"left hem\", \"right hem\")\nmoveto(\"left shoulder\", \"right shoulder\")\nrelease()\n"
  - id: b2t-17
    category: synonym
    instruction: fold the jeans from the hems up to the waistband
    garment: trousers
    expected: "grasp(\"left leg outer\", \"right leg outer\")\nmoveto(\"left waist\", \"right waist\")\nrelease()\n"
  - id: b2t-18
    category: synonym
    instruction: fold the bath towel diagonally
    garment: towel
    expected: "grasp(\"top left\")\nmoveto(across(\"top left\", \"top right\", \"bottom left\"))\nrelease()\n"

  # ---------------- direction ----------------
  - id: b2t-19
    category: direction
    instruction: fold the towel so the left edge meets the right edge
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\n"
  - id: b2t-20
    category: direction
    instruction: fold the top half of the towel down over the bottom half
    garment: towel
    expected: "grasp(\"top left\", \"top right\")\nmoveto(\"bottom left\", \"bottom right\")\nrelease()\n"
  - id: b2t-21
    category: direction
    instruction: fold the towel toward the left
    garment: towel
    expected: "grasp(\"top right\", \"bottom right\")\nmoveto(\"top left\", \"bottom left\")\nrelease()\n"
  - id: b2t-22
    category: direction
    instruction: fold the t-shirt from the collar down
    garment: tshirt
    # ambiguous: docs state only the bottom-to-top case (hem onto shoulders); top to bottom is
    # taken as its mirror (shoulders grasped, laid onto the hem points).
    expected: "grasp(\"left shoulder\", \"right shoulder\")\nmoveto(\"left hem\", \"right hem\")\nrelease()\n"
  - id: b2t-23
    category: direction
    instruction: fold the skirt from right to left
    garment: skirt
    expected: "grasp(\"right waist\", \"right hem\")\nmoveto(\"left waist\", \"left hem\")\nrelease()\n"
  - id: b2t-24
    category: direction
    instruction: fold the trousers in half, left leg over the right leg
    garment: trousers
    expected: "grasp(\"left waist\", \"left leg outer\")\nmoveto(\"right waist\", \"right leg outer\")\nrelease()\n"
  - id: b2t-25
    category: direction
    instruction: fold the towel top to bottom
    garment: towel
    hidden: ["top right"]
    # like the documented hidden "bottom left" case: the top edge is grasped at the visible
    # "top left" and "top middle", which land on "bottom left" and "bottom middle"
    expected: "grasp(\"top left\", \"top middle\")\nmoveto(\"bottom left\", \"bottom middle\")\nrelease()\n"

  # ---------------- count ----------------
  - id: b2t-26
    category: count
    instruction: fold the towel twice from right to left
    garment: towel
    expected: "grasp(\"top right\", \"bottom right\")\nmoveto(\"top left\", \"bottom left\")\nrelease()\ngrasp(\"top middle\", \"bottom middle\")\nmoveto(\"top left\", \"bottom left\")\nrelease()\n"
  - id: b2t-27
    category: count
    instruction: fold the towel into fourths
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\ngrasp(\"top middle\", \"bottom middle\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\n"
  - id: b2t-28
    category: count
    instruction: fold the towel in eighths
    garment: towel
    # left to right, bottom to top, left to right
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\ngrasp(\"bottom middle\", \"bottom right\")\nmoveto(\"top middle\", \"top right\")\nrelease()\ngrasp(\"top middle\", \"center\")\nmoveto(\"top right\", \"right middle\")\nrelease()\n"
  - id: b2t-29
    category: count
    instruction: fold the towel in thirds like a letter
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(between(\"top left\", \"top right\", 0.667), between(\"bottom left\", \"bottom right\", 0.667))\nrelease()\ngrasp(\"top right\", \"bottom right\")\nmoveto(between(\"top right\", \"top left\", 0.667), between(\"bottom right\", \"bottom left\", 0.667))\nrelease()\n"
  - id: b2t-30
    category: count
    instruction: fold both sides of the towel in to the middle
    garment: towel
    # ambiguous: gate fold; docs do not say which side goes first (left taken first, as in the
    # letter fold) nor whether the second edge meets the flat towel's middle (taken) or the
    # middle of what is left after the first fold.
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top middle\", \"bottom middle\")\nrelease()\ngrasp(\"top right\", \"bottom right\")\nmoveto(\"top middle\", \"bottom middle\")\nrelease()\n"

  # ---------------- position ----------------
  - id: b2t-31
    category: position
    instruction: fold a third of the towel over from the right side
    garment: towel
    expected: "grasp(\"top right\", \"bottom right\")\nmoveto(between(\"top right\", \"top left\", 0.667), between(\"bottom right\", \"bottom left\", 0.667))\nrelease()\n"
  - id: b2t-32
    category: position
    instruction: fold the bottom edge of the towel up to the middle
    garment: towel
    expected: "grasp(\"bottom left\", \"bottom right\")\nmoveto(\"left middle\", \"right middle\")\nrelease()\n"
  - id: b2t-33
    category: position
    instruction: fold the towel from right to left leaving 4 cm
    garment: towel
    # edge lands 4 cm short of the far edge: 1 - 4/36 = 0.889
    expected: "grasp(\"top right\", \"bottom right\")\nmoveto(between(\"top right\", \"top left\", 0.889), between(\"bottom right\", \"bottom left\", 0.889))\nrelease()\n"
  - id: b2t-34
    category: position
    instruction: fold the towel 5 cm over from the left
    garment: towel
    # "fold N cm over": the edge lands at 2 x 5 = 10 cm of 36: 0.278
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(between(\"top left\", \"top right\", 0.278), between(\"bottom left\", \"bottom right\", 0.278))\nrelease()\n"
  - id: b2t-35
    category: position
    instruction: fold the left edge of the towel 60% of the way across
    garment: towel
    expected: "grasp(\"top left\", \"bottom left\")\nmoveto(between(\"top left\", \"top right\", 0.6), between(\"bottom left\", \"bottom right\", 0.6))\nrelease()\n"
  - id: b2t-36
    category: position
    instruction: fold the bottom right corner of the towel in to the centre
    garment: towel
    expected: "grasp(\"bottom right\")\nmoveto(\"center\")\nrelease()\n"

  # ---------------- receptacle ----------------
  - id: b2t-37
    category: receptacle
    instruction: place the napkin in the box
    garment: towel
    # ambiguous: the place example's steps are not printed in the docs; grasping the two top
    # corners is implied by the documented fold-then-box case (see header).
    expected: "grasp(\"top left\", \"top right\")\nmoveto(box)\nrelease()\n"
  - id: b2t-38
    category: receptacle
    instruction: fold the towel right to left and then put it in the box
    garment: towel
    # after the right-to-left fold "top right" is folded away: nearest corner of the folded cloth
    # is "top middle"; "top left" stays
    expected: "grasp(\"top right\", \"bottom right\")\nmoveto(\"top left\", \"bottom left\")\nrelease()\ngrasp(\"top left\", \"top middle\")\nmoveto(box)\nrelease()\n"
  - id: b2t-39
    category: receptacle
    instruction: put the tee on the rack
    garment: tshirt
    # ambiguous: the hang example's steps are not printed in the docs; hem grasp inferred (see header).
    expected: "grasp(\"left hem\", \"right hem\")\nmoveto(hanger)\nrelease()\n"
  - id: b2t-40
    category: receptacle
    instruction: hang up the t-shirt
    garment: tshirt
    hidden: ["right hem"]
    # mirror of the documented substitution: hidden "right hem" -> "right armpit"
    expected: "grasp(\"left hem\", \"right armpit\")\nmoveto(hanger)\nrelease()\n"
  - id: b2t-41
    category: receptacle
    instruction: fold the towel in half from the bottom up, then stow it in the box
    garment: towel
    # a bottom-to-top fold leaves the top edge in place, so the place template's corners stay
    expected: "grasp(\"bottom left\", \"bottom right\")\nmoveto(\"top left\", \"top right\")\nrelease()\ngrasp(\"top left\", \"top right\")\nmoveto(box)\nrelease()\n"

  # ---------------- refusal ----------------
  - id: b2t-42
    category: refusal
    instruction: iron out the creases in the tee
    expected: null
    refusal_mentions: iron
  - id: b2t-43
    category: refusal
    instruction: fold the sweater
    expected: null
    refusal_mentions: sweater
  - id: b2t-44
    category: refusal
    instruction: fold the jacket in half
    expected: null
    refusal_mentions: jacket
  - id: b2t-45
    category: refusal
    instruction: put the towel and the skirt in the box
    expected: null
  - id: b2t-46
    category: refusal
    instruction: fold the towel from left to right leaving 50 cm
    expected: null
  - id: b2t-47
    category: refusal
    instruction: fold the sleeves of the towel in
    expected: null
    refusal_mentions: sleeve
  - id: b2t-48
    category: refusal
    instruction: hang the hat on the hanger
    expected: null
    refusal_mentions: hat
