"""Words the instruction reader knows: verbs per task family, receptacles, sides, counts and units.

Data only; intent.py reads it. Phrases are normalised text (lower case, single spaces, no punctuation).
"""

from __future__ import annotations

# Verb phrases that name a task family. Longer phrases are tried first, so "put away" beats "put".
FAMILY_VERBS: dict[str, tuple[str, ...]] = {
    "fold": (
        "fold up", "fold over", "fold in", "fold", "folds", "folding", "refold", "crease", "double over",
        "tuck in", "tuck", "halve", "make a triangle", "trifold", "tri fold", "double", "flip over", "flip",
    ),
    "flatten": (
        "flatten", "flatten out", "smooth out", "smooth", "spread out", "spread", "unfold", "unwrinkle",
        "lay flat", "lay out", "straighten out", "straighten", "even out", "stretch out", "tidy up",
        "tidy", "uncrumple", "uncrease", "de wrinkle", "dewrinkle", "iron out the wrinkles",
        "lay",
    ),
    "hang": ("hang up", "hang", "drape", "hook"),
    "place": (
        "put away", "pack away", "store", "stow", "pack", "place", "put", "drop", "deposit", "move",
        "carry", "transfer", "tuck away", "throw", "toss", "bring",
    ),
}  # fmt: skip

# Requests this planner cannot carry out with the six primitives: refuse instead of guessing.
UNSUPPORTED_VERBS: tuple[str, ...] = (
    "iron", "wash", "dry", "cut", "sew", "stitch", "wear", "launder", "burn", "tie", "knot", "roll",
    "button", "unbutton", "zip", "unzip", "dye", "bleach", "steam", "knit", "mend", "rip", "tear",
    "twist", "wring", "shake", "turn inside out", "inside out", "clean", "scrub", "rinse", "soak",
    "measure", "cook", "paint", "crumple", "scrunch", "ball up",
)  # fmt: skip

# Garments outside the ontology (so "fold the sweater" is refused, not planned as a towel).
UNSUPPORTED_GARMENTS: tuple[str, ...] = (
    "sweater", "jumper", "jacket", "coat", "hoodie", "dress", "sock", "socks", "scarf", "blanket",
    "sheet", "bedsheet", "glove", "gloves", "hat", "cap", "bra", "underwear", "blouse", "vest",
    "pillowcase", "tablecloth", "shoe", "shoes", "necktie",
)  # fmt: skip

RECEPTACLE_WORDS: dict[str, tuple[str, ...]] = {
    "hanger": (
        "clothes hanger", "coat hanger", "hanger", "clothes rack", "rack", "rail", "bar", "rod",
        "hook", "peg", "clothesline", "washing line", "clothes line",
    ),
    "box": (
        "storage box", "box", "bin", "basket", "container", "crate", "tub", "drawer", "hamper", "tray",
        "chest", "carton", "suitcase",
    ),
}  # fmt: skip
RECEPTACLE_FAMILY: dict[str, str] = {"hanger": "hang", "box": "place"}

# Side words -> a unit motion in the garment's frame: (x, y), x to the right, y toward the bottom.
SIDE_VECTORS: dict[str, tuple[int, int]] = {
    "left": (-1, 0), "right": (1, 0), "top": (0, -1), "bottom": (0, 1),
    "upper": (0, -1), "lower": (0, 1),
    "top left": (-1, -1), "upper left": (-1, -1), "left top": (-1, -1),
    "top right": (1, -1), "upper right": (1, -1), "right top": (1, -1),
    "bottom left": (-1, 1), "lower left": (-1, 1), "left bottom": (-1, 1),
    "bottom right": (1, 1), "lower right": (1, 1), "right bottom": (1, 1),
}  # fmt: skip

# Garment parts that stand for a side, per garment (the opening toward the image top).
PART_SIDES: dict[str, dict[str, str]] = {
    "tshirt": {
        "hem": "bottom", "bottom hem": "bottom", "collar": "top", "neck": "top", "neckline": "top",
        "shoulders": "top", "shoulder": "top",
    },
    "trousers": {
        "waist": "top", "waistband": "top", "legs": "bottom", "leg openings": "bottom",
        "cuffs": "bottom", "ankles": "bottom", "hems": "bottom", "hem": "bottom",
    },
    "skirt": {"waist": "top", "waistband": "top", "hem": "bottom", "hemline": "bottom"},
    "towel": {},
}  # fmt: skip

# Nouns that may follow a side word: "the left edge", "the top half", "the left leg".
PART_NOUNS: tuple[str, ...] = (
    "side", "sides", "edge", "edges", "half", "halves", "part", "portion", "corner", "corners", "end",
    "ends", "border", "panel", "flap", "leg", "sleeve", "section", "third", "quarter",
)  # fmt: skip

NUMBER_WORDS: dict[str, int] = {
    "once": 1, "one": 1, "a": 1, "two": 2, "twice": 2, "three": 3, "thrice": 3, "four": 4, "five": 5,
    "six": 6, "seven": 7, "eight": 8, "nine": 9, "ten": 10,
}  # fmt: skip

# "in quarters" means two perpendicular half folds; "in thirds" a letter fold (two opposite folds).
DIVISIONS: dict[str, tuple[str, int]] = {
    "halves": ("halves", 1), "half": ("halves", 1), "quarters": ("halves", 2), "fourths": ("halves", 2),
    "four": ("halves", 2), "eighths": ("halves", 3), "thirds": ("thirds", 2), "three": ("thirds", 2),
}  # fmt: skip

# Length units at the user-facing surface, to metres.
UNITS_M: dict[str, float] = {
    "mm": 0.001, "millimetre": 0.001, "millimetres": 0.001, "millimeter": 0.001, "millimeters": 0.001,
    "cm": 0.01, "centimetre": 0.01, "centimetres": 0.01, "centimeter": 0.01, "centimeters": 0.01,
    "m": 1.0, "metre": 1.0, "metres": 1.0, "meter": 1.0, "meters": 1.0,
    "inch": 0.0254, "inches": 0.0254,
}  # fmt: skip

# Fractions of the garment, as words.
FRACTION_WORDS: dict[str, float] = {
    "a third": 1 / 3, "one third": 1 / 3, "1/3": 1 / 3, "third": 1 / 3,
    "a quarter": 0.25, "one quarter": 0.25, "1/4": 0.25, "quarter": 0.25, "a fourth": 0.25,
    "two thirds": 2 / 3, "2/3": 2 / 3, "three quarters": 0.75, "3/4": 0.75,
    "a fifth": 0.2, "one fifth": 0.2, "1/5": 0.2,
}  # fmt: skip

STOPWORDS: frozenset[str] = frozenset(
    "the a an it its this that please then and to of in on into onto with by for from my your".split()
)
