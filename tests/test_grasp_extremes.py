"""grasp_extremes(): a pile whose keypoints are hidden or bunched is picked up at its silhouette's ends."""

from __future__ import annotations

import numpy as np
import pytest
from loop_scene import towel
from test_loop import _run

from clasp_cli.dsl.checker import CheckContext, check_plan
from clasp_cli.dsl.plan_text import parse_plan_text
from clasp_cli.dsl.primitive_spec import default_primitives
from clasp_cli.loop.cycles import split_cycles
from clasp_cli.primitives import PrimitiveError
from clasp_cli.primitives.grasp_extremes import contact_points, silhouette_ends

LAY_OUT = "garment towel\ngrasp_extremes()\nstretch()\nlay()\n"


def _rectangle(width: float, height: float, step: float = 0.005, z: float = 0.01) -> np.ndarray:
    xs, ys = np.meshgrid(np.arange(-width / 2, width / 2 + 1e-9, step), np.arange(0, height + 1e-9, step))
    return np.stack([xs.ravel(), ys.ravel(), np.full(xs.size, z)], axis=1)


def test_the_silhouettes_ends_are_its_two_farthest_points():
    a, b = silhouette_ends(_rectangle(0.4, 0.1))
    assert np.linalg.norm((a - b)[:2]) == pytest.approx(np.hypot(0.4, 0.1), abs=1e-9)  # a diagonal


def test_the_arms_close_inside_the_outline_at_the_surfaces_height():
    surface = _rectangle(0.4, 0.1, z=0.02)
    left, right = sorted(contact_points(surface, inset=0.015, min_gap=0.05), key=lambda p: p[0])
    ends = sorted(silhouette_ends(surface), key=lambda p: p[0])
    assert np.linalg.norm((left - ends[0])[:2]) == pytest.approx(0.015, abs=1e-9)
    assert np.linalg.norm((right - ends[1])[:2]) == pytest.approx(0.015, abs=1e-9)
    assert left[2] == right[2] == pytest.approx(0.02)


def test_a_silhouette_too_small_to_hold_apart_is_refused():
    with pytest.raises(PrimitiveError, match="across"):
        contact_points(_rectangle(0.03, 0.02), inset=0.015, min_gap=0.05)


def test_the_checker_counts_both_arms_as_holding_after_it():
    assert not check_plan(parse_plan_text(LAY_OUT), CheckContext())  # stretch() needs two held: it has them
    busy = check_plan(parse_plan_text('garment towel\ngrasp("top left")\ngrasp_extremes()\n'), CheckContext())
    assert "arm-busy" in [d.code for d in busy]


def test_its_cycle_runs_to_the_lay_out_that_lets_go():
    cycles = split_cycles(parse_plan_text(LAY_OUT + LAY_OUT.split("\n", 1)[1]).steps, default_primitives())
    assert [[s.primitive for s in c] for c in cycles] == [["grasp_extremes", "stretch", "lay"]] * 2


def test_the_planner_falls_back_to_it_when_the_keypoints_are_bunched():
    from clasp_cli.observation import OracleObserver
    from clasp_cli.planning.embedded.flattening import flatten_cycle

    scene = towel()
    centre = scene.keypoints["center"].copy()
    for name in scene.keypoints:  # a tight pile: every keypoint within 2 cm of the centre
        scene.keypoints[name] = centre + np.r_[np.random.default_rng(len(name)).uniform(-0.01, 0.01, 2), 0]
    steps, why = flatten_cycle("towel", OracleObserver().observe(scene))
    assert [s.primitive for s in steps] == ["grasp_extremes", "stretch", "lay"]
    assert "silhouette" in why


def test_an_episode_lays_the_towel_out_from_its_silhouettes_ends():
    scene = towel(scale=0.6, lay_out=0.3)
    result = _run("flatten-towel", scene, LAY_OUT, max_cycles=1)
    (cycle,) = result.cycles
    assert cycle["steps"].startswith("grasp_extremes()")
    held = [n for n in scene.grasped_at]  # the kinematic towel holds the keypoints nearest the contacts
    assert len(held) == 2 and all(n in ("top left", "top right", "bottom left", "bottom right") for n in held)
    assert cycle["measure"]["progress"] > 0
