"""The embedded planner: every task phrasing, unseen requirements, geometry, hidden keypoints, refusals."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from benchmarks.planner_cases import nominal_keypoints, same_steps
from clasp_cli.dsl.checker import CheckContext, check_plan
from clasp_cli.dsl.keypoints import Keypoint, KeypointSet
from clasp_cli.dsl.plan_text import parse_plan_text, plan_to_text
from clasp_cli.dsl.task_library import default_tasks
from clasp_cli.planning import PlanningError, make_planner
from clasp_cli.planning.embedded.planner import EmbeddedPlanner

LIBRARY = default_tasks()
PLANNER = EmbeddedPlanner()


def steps(text: str, garment: str):
    return parse_plan_text(text, "<expected>", garment).steps


def plan(instruction: str, **kwargs):
    return PLANNER.plan(instruction, task_library=LIBRARY, **kwargs)


PHRASINGS = [(t.task.id, p) for t in LIBRARY for p in t.task.instructions]


@pytest.mark.parametrize("task_id, instruction", PHRASINGS)
def test_every_task_phrasing_gives_a_checked_plan_and_resolves_its_task(task_id, instruction):
    loaded = LIBRARY[task_id]
    result = plan(instruction)
    ctx = CheckContext(scene=loaded.task.scene)
    assert not [d for d in check_plan(result.plan, ctx) if d.is_error]
    assert result.task_id == task_id and result.family == loaded.task.family
    assert len(result.plan.steps) <= loaded.task.max_steps
    # Only seen tasks are ever adapted: an unseen task's example never reaches the planner.
    assert all(LIBRARY[r["task"]].task.split == "seen" for r in result.record.retrieved)


@pytest.mark.parametrize("task_id", [t.task.id for t in LIBRARY if t.task.split == "unseen"])
def test_unseen_tasks_are_planned_as_their_held_out_examples(task_id):
    """The unseen tasks' examples were never shown to the planner; its plans agree with them."""
    loaded = LIBRARY[task_id]
    assert same_steps(plan(loaded.task.instructions[0]).plan.steps, loaded.example.steps)


def test_half_folds_move_the_edge_onto_its_mirror_image():
    assert plan_to_text(plan("fold the towel from top to bottom").plan).endswith(
        'grasp("top left", "top right")\nmoveto("bottom left", "bottom right")\nrelease()\n'
    )
    diagonal = plan("fold the towel diagonally").plan.steps
    assert [a.name for a in diagonal[0].args] == ["top left"]
    (landing,) = diagonal[1].args  # along the diagonal: bottom right only on a square towel
    assert (landing.kind, landing.point, landing.start, landing.end) == (
        "across",
        "top left",
        "top right",
        "bottom left",
    )


def test_second_fold_grasps_the_crease_of_the_first():
    result = plan("fold the towel twice from left to right").plan
    expected = """grasp("top left", "bottom left")
moveto("top right", "bottom right")
release()
grasp("top middle", "bottom middle")
moveto("top right", "bottom right")
release()"""
    assert same_steps(result.steps, steps(expected, "towel"))


def test_third_fold_targets_two_thirds_of_the_way():
    moveto = plan("fold a third of the towel over from the left").plan.steps[1]
    assert [(a.start, a.end, a.fraction) for a in moveto.args] == [
        ("top left", "top right", 0.667),
        ("bottom left", "bottom right", 0.667),
    ]


def towel_keypoints(width_px: float, hidden=()) -> KeypointSet:
    """An upright towel of the given pixel width, square, in a 224 px image."""
    x0, y0 = 20.0, 20.0
    grid = {
        "top left": (0, 0), "top middle": (0.5, 0), "top right": (1, 0), "left middle": (0, 0.5),
        "center": (0.5, 0.5), "right middle": (1, 0.5), "bottom left": (0, 1), "bottom middle": (0.5, 1),
        "bottom right": (1, 1),
    }  # fmt: skip
    return KeypointSet(
        garment="towel",
        keypoints={
            n: Keypoint(u=x0 + fx * width_px, v=y0 + fy * width_px, visible=n not in hidden)
            for n, (fx, fy) in grid.items()
        },
    )


def test_margin_uses_the_garment_size_from_the_keypoints():
    # 100 px of a 224 px image that spans 0.9 m: the towel is 0.402 m wide; 5 cm is 12.4% of it.
    result = plan("fold the towel from left to right, leaving 5 cm", keypoints=towel_keypoints(100))
    fraction = result.plan.steps[1].args[0].fraction
    assert fraction == pytest.approx(1 - 0.05 / (100 * 0.9 / 224), abs=1e-3)
    wide = make_planner("embedded", camera_width_m=1.8).plan(
        "fold the towel from left to right, leaving 5 cm", keypoints=towel_keypoints(100)
    )
    assert wide.plan.steps[1].args[0].fraction == pytest.approx(1 - 0.05 / (100 * 1.8 / 224), abs=1e-3)


def test_rotated_garment_folds_in_its_own_frame():
    # The towel turned 90 degrees clockwise in the image: its "left" edge is now at the top.
    kps = towel_keypoints(120)
    rotated = {}
    for name, kp in kps.keypoints.items():
        u, v = kp.u - 80, kp.v - 80
        rotated[name] = Keypoint(u=112 - v, v=112 + u)
    result = plan(
        "fold the towel from left to right", keypoints=KeypointSet(garment="towel", keypoints=rotated)
    )
    assert same_steps(result.plan.steps, LIBRARY["fold-towel"].example.steps)


def test_hidden_contact_point_is_replaced_by_a_visible_point_on_the_same_edge():
    result = plan("fold the towel", keypoints=towel_keypoints(150, hidden=("bottom left",)))
    expected = 'grasp("top left", "left middle")\nmoveto("top right", "right middle")\nrelease()'
    assert same_steps(result.plan.steps, steps(expected, "towel"))
    ctx = CheckContext(keypoints=towel_keypoints(150, hidden=("bottom left",)))
    assert not [d for d in check_plan(result.plan, ctx) if d.is_error]


def test_a_hidden_target_is_named_as_the_mirror_image_across_the_fold_line():
    result = plan("fold the towel", keypoints=towel_keypoints(150, hidden=("top right", "right middle")))
    moveto = result.plan.steps[1]
    assert moveto.primitive == "moveto"
    top, bottom = moveto.args  # top left's landing is hidden, bottom left's is bottom right
    assert (top.kind, top.point, {top.start, top.end}) == (
        "across",
        "top left",
        {"top middle", "bottom middle"},
    )
    assert (bottom.kind, bottom.name) == ("keypoint", "bottom right")


def test_hidden_target_without_an_equivalent_fails_clearly():
    hidden = ("top right", "right middle", "top middle", "center")  # the fold line keeps one keypoint
    with pytest.raises(PlanningError) as info:
        plan("fold the towel", keypoints=towel_keypoints(150, hidden=hidden))
    assert "fold target" in info.value.message and "visible keypoints" in info.value.hint


def test_hidden_template_point_uses_an_outline_neighbour():
    result = plan("hang the T-shirt on the hanger", keypoints=nominal_keypoints("tshirt", ["left hem"]))
    assert [a.name for a in result.plan.steps[0].args] == ["left armpit", "right hem"]
    assert any("left hem" in note for note in result.record.notes)


@pytest.mark.parametrize(
    "instruction, fragment",
    [
        ("iron the shirt", "cannot iron"),
        ("fold the sweater", "not a garment"),
        ("make the towel nice", "cannot tell what"),
        ("fold it", "which garment"),
        ("fold 30 cm of the towel over from the top", "past the far edge"),
        ("fold the towel from top to bottom, leaving 50 cm", "leaves nothing to fold"),
        ("fold the sleeves of the skirt in", "no sleeves"),
    ],
)
def test_refusals_are_clear(instruction, fragment):
    with pytest.raises(PlanningError) as info:
        plan(instruction)
    assert fragment in info.value.message
    assert info.value.record is not None and not info.value.record.ok


def test_keypoints_of_another_garment_are_refused():
    with pytest.raises(PlanningError, match="speaks of a skirt but the garment given is a towel"):
        plan("fold the skirt", keypoints=towel_keypoints(100))


def test_scene_without_the_receptacle_fails_the_check():
    with pytest.raises(PlanningError) as info:
        plan("hang the towel on the hanger", scene=LIBRARY["place-towel"].task.scene)
    assert "missing-receptacle" in {d.code for d in info.value.diagnostics}


def test_record_says_what_happened():
    record = plan("fold the T-shirt in thirds").record
    data = record.to_dict()
    assert data["ok"] and data["planner"] == "embedded" and data["task_id"] == "fold-tshirt-thirds"
    assert data["intent"]["clauses"][0]["fold"]["pattern"] == "thirds"
    assert data["retrieved"][0]["task"] == "fold-tshirt" and data["latency_s"] > 0
    assert plan("fold the towel in thirds").task_id is None  # no task file asks for that


def test_plans_are_deterministic():
    first = plan_to_text(plan("fold the T-shirt in thirds").plan)
    assert all(plan_to_text(plan("fold the T-shirt in thirds").plan) == first for _ in range(3))


FRAGMENTS = st.tuples(
    st.sampled_from(["fold", "please fold", "neatly fold", "crease", "hang", "flatten", "put", "store"]),
    st.sampled_from(["the towel", "the T-shirt", "the pants", "the skirt", "the cloth", "it"]),
    st.sampled_from(
        ["", "in half", "from left to right", "from the bottom up", "diagonally", "twice", "in thirds",
         "in quarters", "to the center", "leaving 4 cm", "on the hanger", "into the box", "lengthwise",
         "three times", "right over left", "a third of the way", "then in half again"]
    ),
    st.sampled_from(["towel", "tshirt", "trousers", "skirt"]),
    st.lists(st.sampled_from(["center", "left hem", "top left", "right waist", "collar"]), max_size=2),
)  # fmt: skip


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(FRAGMENTS)
def test_any_instruction_gives_a_checked_plan_or_a_clear_refusal(parts):
    verb, obj, extra, garment, hidden = parts
    instruction = " ".join(p for p in (verb, obj, extra) if p)
    names = [h for h in hidden if h in nominal_keypoints(garment).keypoints]
    keypoints = nominal_keypoints(garment, names) if names else None
    try:
        result = PLANNER.plan(instruction, garment, keypoints, LIBRARY)
    except PlanningError as exc:
        assert exc.message and exc.record is not None
        return
    ctx = CheckContext(
        keypoints=keypoints, scene=LIBRARY[result.task_id].task.scene if result.task_id else None
    )
    assert not [d for d in check_plan(result.plan, ctx) if d.is_error]
    assert result.plan.garment in {garment, *(g for g in ("towel", "tshirt", "trousers", "skirt"))}
    assert np.isfinite([a.fraction for s in result.plan.steps for a in s.args if a.kind == "between"]).all()
