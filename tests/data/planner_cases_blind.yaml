# A second batch, written after the planner was finished and scored once without changes (the figure in
# docs/planning.md is that first run). Same format as planner_cases.yaml.
cases:
  - {id: blind-01, category: paraphrase, instruction: could you fold the towel for me, garment: towel,
     expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\n"}
  - {id: blind-02, category: paraphrase, instruction: fold the hand towel in half from left to right, garment: towel,
     expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\n"}
  - {id: blind-03, category: direction, instruction: fold the towel so that the right side lies on the left side, garment: towel,
     expected: "grasp(\"top right\", \"bottom right\")\nmoveto(\"top left\", \"bottom left\")\nrelease()\n"}
  - {id: blind-04, category: direction, instruction: "fold the towel's top edge down to meet the bottom edge", garment: towel,
     expected: "grasp(\"top left\", \"top right\")\nmoveto(\"bottom left\", \"bottom right\")\nrelease()\n"}
  - {id: blind-05, category: direction, instruction: flip the bottom half of the towel up, garment: towel,
     expected: "grasp(\"bottom left\", \"bottom right\")\nmoveto(\"top left\", \"top right\")\nrelease()\n"}
  - {id: blind-06, category: direction, instruction: "fold the towel along its diagonal, from the bottom left corner", garment: towel,
     expected: "grasp(\"bottom left\")\nmoveto(across(\"bottom left\", \"top left\", \"bottom right\"))\nrelease()\n"}
  # (2026-12-16) blind-06 now expects the diagonal fold along the diagonal (issue 12: across(...));
  # blind-12 expected a refusal while shorts were not a category (issue 13); since the shorts card (issue 18,
  # 2026-12-17) it expects the place plan, and blind-23 (fold the dress) the dress card's half fold.
  - {id: blind-07, category: position, instruction: fold the right third of the towel over, garment: towel,
     expected: "grasp(\"top right\", \"bottom right\")\nmoveto(between(\"top left\", \"top right\", 0.333), between(\"bottom left\", \"bottom right\", 0.333))\nrelease()\n"}
  - {id: blind-08, category: position, instruction: "fold the towel from bottom to top, leaving a 4 cm strip at the top", garment: towel,
     expected: "grasp(\"bottom left\", \"bottom right\")\nmoveto(between(\"bottom left\", \"top left\", 0.889), between(\"bottom right\", \"top right\", 0.889))\nrelease()\n"}
  - {id: blind-09, category: sequence, instruction: "fold the towel into quarters, then put it in the box", garment: towel,
     expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\ngrasp(\"top middle\", \"bottom middle\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\ngrasp(between(\"top left\", \"top right\", 0.75), \"top right\")\nmoveto(box)\nrelease()\n"}
  - {id: blind-10, category: hang, instruction: hang the pants up by the legs, garment: trousers,
     expected: "grasp(\"left leg outer\", \"right leg outer\")\nmoveto(hanger)\nrelease()\n"}
  - {id: blind-11, category: hang, instruction: put the T-shirt on a coat hanger, garment: tshirt,
     expected: "grasp(\"left hem\", \"right hem\")\nmoveto(hanger)\nrelease()\n"}
  - {id: blind-12, category: place, instruction: place the shorts in the box, garment: shorts,
     expected: "grasp(\"left waist\", \"right waist\")\nmoveto(box)\nrelease()\n"}
  - {id: blind-13, category: flatten, instruction: flatten the rag, garment: towel,
     expected: "grasp(\"top left\", \"bottom right\")\npull()\nrelease()\ngrasp(\"top right\", \"bottom left\")\npull()\nrelease()\n"}
  - {id: blind-14, category: flatten, instruction: smooth out the wrinkled pants, garment: trousers,
     expected: "grasp(\"left waist\", \"right leg outer\")\npull()\nrelease()\ngrasp(\"right waist\", \"left leg outer\")\npull()\nrelease()\n"}
  - {id: blind-15, category: direction, instruction: fold the T-shirt from left to right, garment: tshirt,
     expected: "grasp(\"left shoulder\", \"left hem\")\nmoveto(\"right shoulder\", \"right hem\")\nrelease()\n"}
  - {id: blind-16, category: direction, instruction: fold the top half of the T-shirt down over the bottom half, garment: tshirt,
     expected: "grasp(\"left shoulder\", \"right shoulder\")\nmoveto(\"left hem\", \"right hem\")\nrelease()\n"}
  - {id: blind-17, category: direction, instruction: "fold the trousers in half, waist to cuffs", garment: trousers,
     expected: "grasp(\"left waist\", \"right waist\")\nmoveto(between(\"left leg outer\", \"right leg outer\", 0.2), between(\"left leg outer\", \"right leg outer\", 0.8))\nrelease()\n"}
  - {id: blind-18, category: times, instruction: "fold the skirt in half from left to right, then in half again", garment: skirt,
     expected: "grasp(\"left waist\", \"left hem\")\nmoveto(\"right waist\", \"right hem\")\nrelease()\ngrasp(\"hem middle\", \"right hem\")\nmoveto(\"waist middle\", \"right waist\")\nrelease()\n"}
  - {id: blind-19, category: corner, instruction: "fold the towel's bottom right corner to the top left corner", garment: towel,
     expected: "grasp(\"bottom right\")\nmoveto(\"top left\")\nrelease()\n"}
  - {id: blind-20, category: paraphrase, instruction: fold the towel in half the long way, garment: towel,
     expected: "grasp(\"top left\", \"bottom left\")\nmoveto(\"top right\", \"bottom right\")\nrelease()\n"}
  - {id: blind-21, category: direction, instruction: fold the pants from the bottom up, garment: trousers,
     expected: "grasp(\"left leg outer\", \"right leg outer\")\nmoveto(\"left waist\", \"right waist\")\nrelease()\n"}
  - {id: blind-22, category: refuse, instruction: polish the towel, expected: null}
  - {id: blind-23, category: refuse, instruction: fold the dress, garment: dress,
     expected: "grasp(\"left shoulder\", \"left hem\")\nmoveto(\"right shoulder\", \"right hem\")\nrelease()\n"}
  - {id: blind-24, category: refuse, instruction: "fold the towel from left to right, leaving 40 cm", expected: null}
  - {id: blind-25, category: refuse, instruction: hang the T-shirt and fold the towel, expected: null}
