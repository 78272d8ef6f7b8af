"""Words the instruction reader knows: verbs per task family, receptacles, sides, counts and units.

Data only; intent.py reads it. The garments' own words (part names, grasp parts) come from the garment
cards. Phrases are normalised text (lower case, single spaces, no punctuation).
"""

from __future__ import annotations

from clasp_cli.garments.ontology import CARDS, GARMENT_ALIASES

# Verb phrases that name a task family. Longer phrases are tried first, so "put away" beats "put".
FAMILY_VERBS: dict[str, tuple[str, ...]] = {
    "fold": (
        "fold up", "fold over", "fold in", "fold", "folds", "folding", "folded", "refold", "crease",
        "double over",
        "tuck in", "tuck", "halve", "make a triangle", "trifold", "tri fold", "double", "flip over", "flip",
    ),
    "flatten": (
        "flatten", "flatten out", "smooth out", "smooth", "spread out", "spread", "unfold", "unwrinkle",
        "lay flat", "lay out", "straighten out", "straighten", "even out", "stretch out", "tidy up",
        "tidy", "uncrumple", "uncrease", "de wrinkle", "dewrinkle", "iron out the wrinkles",
        "lay", "flattened", "smoothed", "spread flat",
    ),
    "hang": ("hang up", "hang", "hung", "hanging", "drape", "draped", "hook"),
    "place": (
        "put away", "pack away", "store", "stow", "stow away", "pack", "packed", "place", "placed", "put",
        "drop", "deposit", "move", "carry", "transfer", "tuck away", "throw", "toss", "bring", "stored",
    ),
}  # fmt: skip

# Requests this planner cannot carry out with the six primitives: refuse instead of guessing.
UNSUPPORTED_VERBS: tuple[str, ...] = (
    "iron", "wash", "dry", "cut", "sew", "stitch", "wear", "launder", "burn", "tie", "knot", "roll",
    "button", "unbutton", "zip", "unzip", "dye", "bleach", "steam", "knit", "mend", "rip", "tear",
    "twist", "wring", "shake", "turn inside out", "inside out", "clean", "scrub", "rinse", "soak",
    "measure", "cook", "paint", "crumple", "scrunch", "ball up",
)  # fmt: skip

# Garments outside the ontology (so "fold the sweater" is refused, not planned as a towel); a word that a
# garment card claims is not among them.
_OTHER_GARMENTS: tuple[str, ...] = (
    "sweater", "jumper", "jacket", "coat", "hoodie", "dress", "sock", "socks", "scarf", "blanket",
    "sheet", "bedsheet", "glove", "gloves", "hat", "cap", "bra", "underwear", "blouse", "vest",
    "pillowcase", "tablecloth", "shoe", "shoes", "necktie", "shorts", "short pants", "trunks", "leggings",
    "cardigan", "pullover", "sweatshirt", "parka", "gown", "robe", "bathrobe", "kimono", "swimsuit",
    "beanie", "mitten", "mittens", "stocking", "stockings", "tights", "handkerchief", "bandana",
    "pyjamas", "pajamas", "onesie", "overalls", "apron", "duvet", "quilt", "curtain", "mat", "rug",
)  # fmt: skip
UNSUPPORTED_GARMENTS: tuple[str, ...] = tuple(w for w in _OTHER_GARMENTS if w not in GARMENT_ALIASES)

# Part words that name the garment when the instruction does not ("fold the sleeves" -> tshirt).
PART_GARMENT: dict[str, str] = {}
for _card in CARDS.values():
    for _word in _card.implied_by:
        PART_GARMENT.setdefault(_word, _card.name)

# Everyday flattening said without a flattening verb: "get the wrinkles out", "remove the creases".
FLATTEN_NOUNS: tuple[str, ...] = ("wrinkles", "wrinkle", "creases", "crinkles", "rumples", "kinks")
FLATTEN_CUES: tuple[str, ...] = (
    "get", "getting", "take", "taking", "remove", "removing", "work", "working", "smooth", "smoothing",
    "shake", "pull", "pulling", "rid of", "free of", "out",
)  # fmt: skip

# Handling verbs that only say which garment is meant ("take the towel and fold it"): such a clause is
# not a task of its own. With "by the <part>" it says where to hold the garment (a grasp requirement).
HANDLING_VERBS: tuple[str, ...] = (
    "pick up", "take", "grab", "get", "hold", "grip", "grasp", "seize", "lift", "lift up", "pick",
)  # fmt: skip

# Parts a garment may be held by ("hang the T-shirt by the shoulders"), per garment: the keypoints.
GRASP_PARTS: dict[str, dict[str, tuple[str, ...]]] = {
    name: dict(card.grasp_parts) for name, card in CARDS.items()
}

# Garment parts by name, for "the towel has no hem": a part named for a garment that lacks it is refused.
PART_WORDS: tuple[str, ...] = (
    "hem", "hems", "hemline", "collar", "neck", "neckline", "sleeve", "sleeves", "arms", "shoulder",
    "shoulders", "waist", "waistband", "legs", "leg", "cuffs", "cuff", "ankles", "armpit", "armpits",
    "crotch", "pocket", "pockets", "hood", "button", "buttons", "zipper", "fly", "belt", "label",
)  # fmt: skip

# Words that carry no requirement: politeness, pronouns, manner the planner always aims for, the
# setting. Every other word of an instruction is read by a rule or reported (never silently dropped).
FILLER_WORDS: frozenset[str] = frozenset(
    """
    a an the it its it's them they their this that these those here there me my mine your yours our us
    i im id ive you u we he she his her one ones
    please pls plz kindly could can would will should shall must may might you'd lets let want wanted
    need needs needed like love like to be is are was were being been am do does did done have has had
    get got go going gonna wanna just also now then next first finally afterwards after so very really
    quite nice nicely neat neatly tidily carefully gently properly correctly well good neat clean
    for to of in on into onto at by with from up down out over off about as and or but if
    all both each every whole entire full fully completely rest
    thing stuff piece item garment clothing clothes cloth laundry fabric material
    table surface tabletop workspace desk counter there
    robot hand hands gripper grippers yourself
    make sure ok okay alright hey hi thanks thank yes
    lying lies lie sits sit sitting laid lays
    wrinkled crumpled rumpled crinkled messy creased scrunched bunched dirty fresh washed dry clean
    """.split()
)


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
PART_SIDES: dict[str, dict[str, str]] = {name: dict(card.part_sides) for name, card in CARDS.items()}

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

# Words the direction, position and count rules of intent.py read (beyond the tables above).
POSITION_WORDS: tuple[str, ...] = (
    "way", "halfway", "leave", "leaving", "keep", "keeping", "showing", "exposing", "short", "shy", "gap",
    "margin", "strip", "band", "uncovered", "exposed", "visible", "percent", "center", "middle", "line",
    "centerline", "midline", "meet", "meets", "before", "away", "stopping", "stop", "roughly",
    "approximately", "across", "back", "towards", "toward", "diagonal", "diagonally", "triangle",
    "lengthwise", "lengthways", "long", "widthwise", "widthways", "crosswise", "width", "length", "along",
    "times", "again", "letter", "trifold", "point", "tip", "upwards", "upward", "downwards", "downward",
    "opposite", "other", "top", "bottom", "sides", "side", "edge", "edges", "over", "onto", "lengthways",
)  # fmt: skip
