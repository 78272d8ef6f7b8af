"""Everyday wording: typos read with a note, every word read or reported, held parts honoured,
flattening said without a verb, parts a garment lacks refused, partial folds clamped onto the outline."""

from __future__ import annotations

import pytest

from clasp_cli.dsl.plan_text import plan_to_text
from clasp_cli.planning import PlanningError, make_planner
from clasp_cli.planning.reading.wording import closest_known, edit_distance, read_words


def plan(instruction: str, **options):
    return make_planner("embedded", **options).plan(instruction)


def steps(instruction: str, **options) -> str:
    text = plan_to_text(plan(instruction, **options).plan)
    return "".join(line + "\n" for line in text.splitlines() if not line.startswith(("#", "garment")))


def refusal(instruction: str, **options) -> str:
    with pytest.raises(PlanningError) as info:
        plan(instruction, **options)
    return f"{info.value.message} {info.value.hint or ''}"


# --- spelling -------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("typed", "meant"),
    [("towle", "towel"), ("tshrit", "tshirt"), ("trousres", "trousers"), ("fodl", "fold"),
     ("thrids", "thirds"), ("teh", "the"), ("hnager", "hanger")],
)  # fmt: skip
def test_one_slip_is_read_as_the_one_known_word_within_reach(typed, meant):
    assert closest_known(typed) == meant


def test_a_word_two_known_words_are_equally_close_to_is_not_guessed():
    assert closest_known("hangr") is None  # one edit from "hang" and from "hanger": say nothing
    assert edit_distance("towle", "towel") == 1 and edit_distance("abc", "xyz", limit=1) == 2


def test_a_corrected_plan_says_what_it_read():
    result = plan("fold the towle in half form right to left")
    assert "read 'towle' as 'towel'" in result.record.notes and "read 'form' as 'from'" in result.record.notes
    assert steps("fold the towle in half form right to left") == steps("fold the towel from right to left")


def test_known_words_are_never_corrected():
    reading = read_words("hold the skirt by the waist and hang it")
    assert reading.corrections == [] and reading.unread == []


# --- every word read or reported ------------------------------------------------------------------------
def test_a_word_no_rule_reads_is_a_refusal_that_names_it():
    said = refusal("fold the towel slowly")
    assert "'slowly'" in said and "--lenient" in said


def test_lenient_plans_and_warns_in_the_record():
    result = plan("fold the towel slowly", lenient=True)
    assert any("'slowly'" in w for w in result.record.warnings)
    assert [s.primitive for s in result.plan.steps] == ["grasp", "moveto", "release"]


def test_no_garment_refusal_suggests_the_closest_garment_word():
    assert "did you mean 'towel'" in refusal("fold the twl")  # too short to correct: suggested


# --- garments the ontology lacks, parts a garment lacks ----------------------------------------------------
@pytest.mark.parametrize("garment", ["sweater", "socks", "hat", "jacket", "leggings"])
def test_an_unsupported_category_is_refused_with_the_supported_list(garment):
    said = refusal(f"fold the {garment}")
    assert garment in said and "towel, tshirt, trousers, skirt" in said


def test_a_part_the_garment_lacks_is_refused_not_ignored():
    said = refusal("fold the towel's hem up")
    assert "a towel has no hem" in said


# --- held parts ----------------------------------------------------------------------------------------
def test_hang_by_a_named_part_holds_those_keypoints():
    assert steps("hang the T-shirt by the shoulders") == (
        'grasp("left shoulder", "right shoulder")\nmoveto(hanger)\nrelease()\n'
    )
    assert steps("hold the shirt by the collar and hang it") == 'grasp("collar")\nmoveto(hanger)\nrelease()\n'
    assert steps("put the trousers in the box by the waistband").startswith(
        'grasp("left waist", "right waist")'
    )


def test_a_handling_clause_is_not_a_task_of_its_own():
    assert steps("take the towel and fold it in half top to bottom") == steps(
        "fold the towel from top to bottom"
    )


def test_a_held_part_a_fold_cannot_honour_is_refused_by_name():
    assert "collar" in refusal("fold the T-shirt by the collar")
    assert "cannot hold the towel by the corners" in refusal("fold the towel by its corners")


def test_holding_without_a_task_is_refused():
    assert "not what to do" in refusal("hold the towel by the top corners")


# --- flattening in other words ----------------------------------------------------------------------------
@pytest.mark.parametrize(
    "instruction",
    ["get the wrinkles out of the towel", "take the towel and get the creases out", "spread the towel out",
     "remove the wrinkles from the towel", "smooth the creases out of the towel"],
)  # fmt: skip
def test_flattening_said_without_a_flattening_verb(instruction):
    assert plan(instruction).family == "flatten"


def test_crease_the_verb_still_folds():
    assert plan("crease the towel in half").family == "fold"


# --- partial folds on a narrowing garment -------------------------------------------------------------------
def test_a_partial_upward_skirt_fold_is_held_in_from_the_corners_so_it_lands_on_the_outline():
    result = plan("fold the bottom third of the skirt up")
    text = steps("fold the bottom third of the skirt up")
    assert text.startswith('grasp(between("left hem", "right hem", 0.12)')
    assert 'between("left hem", "left waist", 0.663)' in text
    assert any("land on the outline" in n for n in result.record.notes)
