"""The two surface forms of plans parse into one model and convert losslessly."""

from __future__ import annotations

import pytest

from clasp_cli.dsl.diagnostics import DslError
from clasp_cli.dsl.models import ArmArg, BetweenArg, KeypointArg, NumberArg, ReceptacleArg
from clasp_cli.dsl.plan_text import parse_plan_text, plan_to_text
from clasp_cli.dsl.plan_yaml import parse_plan_yaml, plan_to_yaml

TEXT = """# fold the towel in half from left to right
garment towel
grasp("top left", "bottom left")
moveto("top right", "bottom right")
release()
"""

YAML = """garment: towel
instruction: fold the towel in half from left to right
steps:
  - grasp: [top left, bottom left]
  - moveto: [top right, bottom right]
  - release: []
"""


def test_issue_examples_are_the_same_plan():
    assert parse_plan_text(TEXT) == parse_plan_yaml(YAML)


def test_text_form_is_written_back_verbatim():
    assert plan_to_text(parse_plan_text(TEXT)) == TEXT
    assert plan_to_yaml(parse_plan_yaml(YAML)) == YAML


def test_argument_kinds_in_both_forms():
    text = (
        'garment tshirt\ngrasp("left sleeve", "right sleeve")\nrotate(-90)\n'
        'moveto(between("left hem", "collar", 0.33), hanger)\nrelease(left)\n'
    )
    plan = parse_plan_text(text)
    args = [a for s in plan.steps for a in s.args]
    assert [type(a) for a in args] == [KeypointArg, KeypointArg, NumberArg, BetweenArg, ReceptacleArg, ArmArg]
    assert args[3].fraction == pytest.approx(0.33)
    again = parse_plan_yaml(plan_to_yaml(plan))
    assert again == plan


def test_yaml_reads_strings_by_argument_type():
    plan = parse_plan_yaml("garment: towel\nsteps:\n  - moveto: [hanger]\n  - release: [right]\n")
    assert isinstance(plan.steps[0].args[0], ReceptacleArg)
    assert isinstance(plan.steps[1].args[0], ArmArg)


def test_aliases_stored_canonical():
    plan = parse_plan_text('garment T-shirt\ngrasp("left cuff")\nrelease()\n')
    assert plan.garment == "tshirt"
    assert plan.steps[0].args[0].name == "left sleeve"


def test_comments_blank_lines_and_trailing_comma():
    text = (
        '# fold\n\ngarment towel   # the towel\n\n# now grasp\ngrasp("top left",)  # one arm\n\nrelease()\n'
    )
    plan = parse_plan_text(text)
    assert [s.primitive for s in plan.steps] == ["grasp", "release"]
    assert plan.instruction == "fold"


def test_single_quotes_and_no_final_newline():
    plan = parse_plan_text("garment towel\ngrasp('top left')\nrelease()")
    assert plan.steps[0].args[0].name == "top left"


def test_garment_from_context_when_text_has_none():
    plan = parse_plan_text('grasp("top left")\nrelease()\n', garment="towel")
    assert plan.garment == "towel"


@pytest.mark.parametrize(
    ("text", "code", "line", "column"),
    [
        ('garment towel\ngrasp("top left"\nrelease()\n', "syntax", 2, 17),
        ("garment towel\ngrasp(top left)\n", "syntax", 2, 11),
        ('garment towel\ngrasp("top left") release()\n', "syntax", 2, 19),
        ('garment towel\nmoveto(between("top left", "top right", 1.5))\n', "between-fraction", 2, 41),
        ('garment sock\ngrasp("x")\n', "unknown-garment", 1, 1),
        ('grasp("top left")\n', "missing-garment", 1, 1),
        ("garment towel\ngarment tshirt\n", "duplicate-garment", 2, 1),
        ('garment towel\ngrasp("top left") @\n', "syntax", 2, 19),
    ],
)
def test_text_errors_are_located(text, code, line, column):
    with pytest.raises(DslError) as info:
        parse_plan_text(text, "p.clasp")
    diag = info.value.diagnostics[0]
    assert diag.code == code
    assert (diag.span.line, diag.span.column) == (line, column)
    assert diag.file == "p.clasp"
    assert "^" in diag.render() or diag.span is None


@pytest.mark.parametrize(
    ("text", "code", "line"),
    [
        ("garment: towel\nsteps:\n  - grasp: [top left\n", "yaml-syntax", 4),
        ("garment: towel\nsteps:\n  - grasp: [top left]\n    moveto: [top right]\n", "schema", 3),
        (
            "garment: towel\nsteps:\n  - moveto: [{between: [top left, top right, 2]}]\n",
            "between-fraction",
            3,
        ),
        ("garment: towel\nsteps: {grasp: x}\n", "schema", 2),
        ("garment: towel\nstep: []\n", "schema", 2),
        ("garment: towl\nsteps: []\n", "unknown-garment", 1),
        ("steps: []\n", "missing-garment", None),
        ("garment: towel\nsteps:\n  - grasp: !!python/object/apply:os.system [ls]\n", "yaml-syntax", 3),
        ("- a\n- b\n", "schema", None),
    ],
)
def test_yaml_errors_are_located(text, code, line):
    with pytest.raises(DslError) as info:
        parse_plan_yaml(text, "p.yaml")
    diag = info.value.diagnostics[0]
    assert diag.code == code
    if line is not None:
        assert diag.span is not None and diag.span.line == line
