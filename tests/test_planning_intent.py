"""The rule-based reading of instructions: garment, family, direction, position, times, refusals."""

from __future__ import annotations

import pytest

from clasp_cli.planning.reading.intent import Target, normalise, parse_instruction


def fold_of(text: str, garment: str | None = None):
    intent = parse_instruction(text, garment)
    assert not intent.problems, intent.problems
    (clause,) = intent.clauses
    assert clause.family == "fold"
    return clause.fold


@pytest.mark.parametrize(
    "text, motion",
    [
        ("fold the towel from left to right", (1, 0)),
        ("fold the towel from right to left", (-1, 0)),
        ("fold the towel from top to bottom", (0, 1)),
        ("fold the towel from the bottom up", (0, -1)),
        ("fold the right half of the towel over the left half", (-1, 0)),
        ("fold the left edge onto the right edge of the towel", (1, 0)),
        ("fold the top half of the towel down", (0, 1)),
        ("fold the lower half of the towel up over the upper half", (0, -1)),
        ("fold the towel towards the left", (-1, 0)),
        ("fold the towel downward", (0, 1)),
        ("fold the towel upwards", (0, -1)),
        ("fold the towel diagonally", (1, 1)),
        ("fold the towel diagonally toward the bottom left", (-1, 1)),
        ("fold the towel in half", None),
        ("fold up the towel", None),  # the phrasal verb, not a direction
    ],
)
def test_fold_direction(text, motion):
    assert fold_of(text).motion == motion


def test_left_to_right_and_right_to_left_differ():
    # The whole point of rules: embeddings score these two as the same sentence.
    assert (
        fold_of("fold the towel from left to right").motion
        != fold_of("fold the towel from right to left").motion
    )


@pytest.mark.parametrize(
    "text, garment, motion",
    [
        ("fold the hem up to the collar", "tshirt", (0, -1)),
        ("fold the T-shirt from the hem to the neckline", None, (0, -1)),
        ("fold the trousers from the cuffs up to the waist", None, (0, -1)),
        ("fold the skirt from the waist to the hem", None, (0, 1)),
        ("fold the left leg of the trousers over the right leg", None, (1, 0)),
    ],
)
def test_garment_parts_stand_for_sides(text, garment, motion):
    assert fold_of(text, garment).motion == motion


@pytest.mark.parametrize(
    "text, target",
    [
        ("fold the left third of the towel over", Target("absolute", 2 / 3)),
        ("fold a quarter of the towel from the left", Target("absolute", 0.5)),
        ("fold the left edge of the towel to the center", Target("absolute", 0.5)),
        ("fold the towel from the right three quarters of the way across", Target("absolute", 0.75)),
        ("fold the towel from the left 40% of the way", Target("absolute", 0.4)),
        ("fold the towel from top to bottom, leaving 5 cm", Target("margin", 0.05)),
        ("fold the towel down leaving 2 inches uncovered", Target("margin", 0.0508)),
        ("fold the towel down, 30 mm short of the bottom edge", Target("margin", 0.03)),
        ("fold 10 cm of the left side of the towel over", Target("depth", 0.1)),
        ("fold the towel in half", Target("relative", 1.0)),
    ],
)
def test_fold_position(text, target):
    got = fold_of(text).target
    assert got.kind == target.kind and got.value == pytest.approx(target.value)


@pytest.mark.parametrize(
    "text, times, pattern, counted",
    [
        ("fold the towel twice", 2, "halves", True),
        ("fold the towel in half three times", 3, "halves", True),
        ("fold the towel in quarters", 2, "halves", False),
        ("fold the towel into a strip of quarters", 2, "halves", False),
        ("fold the towel in eighths", 3, "halves", True),
        ("fold the towel in thirds", 2, "thirds", False),
        ("trifold the towel", 2, "thirds", False),
        ("fold both sides of the towel in by a third", 2, "thirds", False),
        ("fold both sides of the towel to the middle", 2, "gate", False),
        ("fold the towel in half", 1, None, False),
    ],
)
def test_fold_times(text, times, pattern, counted):
    spec = fold_of(text)
    assert (spec.times, spec.pattern, spec.counted) == (times, pattern, counted)


def test_corner_and_sleeve_folds():
    corner = fold_of("fold the top left corner of the towel onto the center")
    assert corner.kind == "corner" and corner.points == ("top left", "center")
    sleeves = fold_of("fold the sleeves in", "tshirt")
    assert sleeves.kind == "sleeves" and sleeves.sides == ("left", "right")
    assert fold_of("tuck in the right sleeve of the shirt").sides == ("right",)


@pytest.mark.parametrize(
    "text, family, receptacle",
    [
        ("smooth out the towel", "flatten", None),
        ("tidy up the skirt", "flatten", None),
        ("lay the towel flat", "flatten", None),
        ("hang the towel on the rack", "hang", "hanger"),
        ("put the towel on the hanger", "hang", "hanger"),
        ("drape the shirt over the bar", "hang", "hanger"),
        ("put away the skirt", "place", "box"),
        ("store the pants in the bin", "place", "box"),
        ("lay the towel in the box", "place", "box"),
        ("fold the T-shirt for storage", "fold", None),
        ("move the left edge of the towel onto the right edge", "fold", None),
    ],
)
def test_family_and_receptacle(text, family, receptacle):
    intent = parse_instruction(text)
    assert not intent.problems
    assert (intent.family, intent.clauses[-1].receptacle) == (family, receptacle)


@pytest.mark.parametrize(
    "text, garment",
    [("fold the tee", "tshirt"), ("fold the T-Shirt", "tshirt"), ("fold the jeans", "trousers"),
     ("fold the napkin", "towel"), ("fold the sleeves in", "tshirt"), ("hang the skirt", "skirt")],
)  # fmt: skip
def test_garment_aliases(text, garment):
    assert parse_instruction(text).garment == garment


def test_clauses_split_on_sequencing_only():
    intent = parse_instruction("fold the towel in half, then in half again")
    assert [c.family for c in intent.clauses] == ["fold", "fold"] and intent.clauses[1].fold.again
    intent = parse_instruction("fold the towel and put it in the box")
    assert [c.family for c in intent.clauses] == ["fold", "place"]
    # A comma without a new verb does not start a clause.
    assert len(parse_instruction("fold the towel, left to right").clauses) == 1


@pytest.mark.parametrize(
    "text, problem",
    [
        ("iron the shirt", "cannot iron"),
        ("wash the towel", "cannot wash"),
        ("fold the sweater", "not a garment"),
        ("fold the towel and the skirt", "several garments"),
        ("fold two thirds of the towel over", "past the opposite edge"),
        ("fold the towel from the left to the left", "same side"),
        ("fold the towel nine times", "at most 4"),
    ],
)
def test_problems_are_reported(text, problem):
    problems = parse_instruction(text).problems
    assert problems and problem in problems[0]


def test_given_garment_must_agree():
    assert "speaks of a skirt" in parse_instruction("fold the skirt", "towel").problems[0]
    assert parse_instruction("fold it in half", "towel").garment == "towel"


def test_normalise():
    assert normalise("Fold the T-Shirt, 2.5 cm; 1/3!") == "fold the t shirt, 2.5 cm; 1/3"
