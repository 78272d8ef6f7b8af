"""Semantic checks: every kind of error the issue lists is reported with location and hint."""

from __future__ import annotations

import pytest

from clasp_cli.dsl.checker import CheckContext, check_plan
from clasp_cli.dsl.diagnostics import Source
from clasp_cli.dsl.keypoints import KeypointSet
from clasp_cli.dsl.plan_text import parse_plan_text
from clasp_cli.dsl.scene import HangerSpec, SceneSpec


def diagnose(text: str, **ctx) -> list:
    plan = parse_plan_text(text, "p.clasp")
    return check_plan(plan, CheckContext(source=Source(text, "p.clasp"), **ctx))


def codes(text: str, **ctx) -> list[str]:
    return [d.code for d in diagnose(text, **ctx) if d.is_error]


def test_valid_plan_has_no_diagnostics():
    assert (
        diagnose(
            'garment towel\ngrasp("top left", "bottom left")\nmoveto("top right", "bottom right")\n'
            "release()\n"
        )
        == []
    )


@pytest.mark.parametrize(
    ("body", "code"),
    [
        ('frob("top left")', "unknown-primitive"),
        ('grasp("top left", "top right", "center")', "arity"),
        ("grasp()", "arity"),
        ('grasp("top left")\nrotate("top right")', "arg-type"),
        ('grasp("top left")\nrelease("top left")', "arg-type"),
        ('grasp("top left")\nrotate(720)', "out-of-range"),
        ('grasp("top lft")', "unknown-descriptor"),
        ('moveto("top right")', "nothing-held"),
        ("rotate(90)", "nothing-held"),
        ("pull()", "needs-two"),
        ('grasp("top left")\npull()', "needs-two"),
        ('grasp("top left")\nmoveto("top right", "bottom right")', "target-count"),
        ('grasp("top left", "bottom left")\nmoveto("top right")', "target-count"),
        ('grasp("top left", "bottom left")\ngrasp("center")', "arm-busy"),
        ('grasp("top left")\nmoveto(cupboard)', "unknown-receptacle"),
        ('grasp("top left")\nmoveto("hanger")', "unknown-descriptor"),
        ('grasp("top left")\nrelease(right)', "arm-not-holding"),
    ],
)
def test_each_error_kind(body, code):
    assert code in codes(f"garment towel\n{body}\n")


def test_did_you_mean_hint_and_location():
    (diag,) = [d for d in diagnose('garment tshirt\ngrasp("left sleve")\nrelease()\n') if d.is_error]
    assert diag.hint == 'did you mean "left sleeve"?'
    assert (diag.span.line, diag.span.column) == (2, 7)
    rendered = diag.render()
    assert rendered.startswith("p.clasp:2:7")
    assert 'grasp("left sleve")' in rendered and "^^^^^^^^^^^^" in rendered


def test_quoted_receptacle_gets_a_specific_hint():
    (diag,) = [
        d for d in diagnose('garment towel\ngrasp("top left")\nmoveto("hanger")\nrelease()\n') if d.is_error
    ]
    assert "without quotes" in diag.hint


def test_ending_holding_is_a_warning_only():
    diags = diagnose('garment towel\ngrasp("top left")\nmoveto("bottom right")\n')
    assert [d.code for d in diags] == ["ends-holding"] and not diags[0].is_error


def test_single_receptacle_applies_to_all_held_points():
    assert codes('garment towel\ngrasp("top left", "top right")\nmoveto(hanger)\nrelease()\n') == []


def test_receptacle_must_be_in_the_scene():
    text = 'garment towel\ngrasp("top left", "top right")\nmoveto(box)\nrelease()\n'
    assert codes(text, scene=SceneSpec(hanger=HangerSpec())) == ["missing-receptacle"]
    assert codes(text) == []  # without a scene, any known receptacle is fine


def test_release_one_arm_tracks_which_arm_holds():
    text = 'garment towel\ngrasp("top left", "top right")\nrelease(left)\nmoveto("bottom right")\nrelease()\n'
    assert codes(text) == []


def keypoints(**overrides) -> KeypointSet:
    points = {
        "top left": {"u": 50, "v": 50},
        "top right": {"u": 170, "v": 50},
        "bottom left": {"u": 50, "v": 170, "visible": False},
    }
    points.update(overrides)
    return KeypointSet(garment="towel", keypoints=points)


def test_contact_points_must_be_detected_and_visible():
    text = 'garment towel\ngrasp("bottom left")\nmoveto("bottom right")\nrelease()\n'
    assert codes(text, keypoints=keypoints()) == ["not-visible", "not-detected"]


def test_arm_assignment_uses_detected_positions():
    # Two points: the one further left in the image goes to the left arm, so the arms never cross.
    from clasp_cli.dsl.arms import assign_arms

    assert assign_arms(["top right", "top left"], ["left", "right"], [170, 50], 112) == ["right", "left"]
    assert assign_arms(["center"], ["left", "right"], [30], 112) == ["left"]
    assert assign_arms(["center"], ["right"], [30], 112) == ["right"]


def test_garment_mismatch_with_keypoints():
    assert codes('garment tshirt\ngrasp("collar")\nrelease()\n', keypoints=keypoints()) == [
        "garment-mismatch"
    ]
