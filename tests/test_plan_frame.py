"""Re-observation re-grounds contact points and keeps targets' plan-time meaning (loop/plan_frame.py).

After a fold has moved some keypoints, a later fold's `moveto` target is the place the plan meant on the
garment as it lay when planned, moved only by the garment's rigid motion, if the whole garment moved.
"""

from __future__ import annotations

import numpy as np
from loop_scene import towel
from scenes import TOWEL
from test_loop import _run

from clasp_cli.loop.plan_frame import garment_motion

POINTS = {n: np.array(p, dtype=float) for n, p in TOWEL.items()}


def _turned(points, degrees, shift):
    a = np.radians(degrees)
    rotation = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    return {n: np.r_[rotation @ p[:2] + shift, p[2]] for n, p in points.items()}


def test_a_garment_that_did_not_move_has_no_motion():
    rotation, shift = garment_motion(POINTS, POINTS)
    assert np.allclose(rotation, np.eye(2)) and np.allclose(shift, 0.0)


def test_a_turned_and_shifted_garment_is_fitted():
    rotation, shift = garment_motion(POINTS, _turned(POINTS, 30.0, np.array([0.05, -0.02])))
    assert np.isclose(np.degrees(np.arctan2(rotation[1, 0], rotation[0, 0])), 30.0, atol=0.01)
    assert np.allclose(shift, [0.05, -0.02], atol=1e-6)


def test_a_fold_moves_keypoints_but_not_the_garment():
    folded = dict(POINTS)
    for name in ("top left", "left middle", "bottom left"):  # the left edge laid onto the right one
        folded[name] = POINTS[name.replace("left", "right")] + [0.0, 0.0, 0.006]
    rotation, shift = garment_motion(POINTS, folded)
    assert np.allclose(rotation, np.eye(2)) and np.allclose(shift, 0.0, atol=1e-9)


def test_a_folded_garment_that_slid_moves_its_targets_with_it():
    folded = dict(POINTS)
    folded["top left"] = POINTS["top right"]
    slid = _turned(folded, 0.0, np.array([0.03, 0.0]))
    _, shift = garment_motion(POINTS, slid)
    assert np.allclose(shift, [0.03, 0.0], atol=1e-6)


def _folded_twice(points):
    """Left onto right (x = 0), then bottom onto top (y = 0): the bottom-left quarter has been reflected
    twice, which is a half turn about the centre; the top-right quarter stayed (its centre 2.3 cm off, as
    a dragging fold left it on MuJoCo, fold-towel-three-times variant 29)."""

    def place(name):
        x, y, z = points[name]
        return np.array([abs(x), abs(y), z])

    folded = {name: place(name) + [0.01, 0.01, 0.006] for name in points}  # the folded layers slid 1 cm
    for name in ("top right", "top middle", "right middle"):
        folded[name] = np.array(points[name], dtype=float)
    folded["center"] = np.array([0.012, 0.019, 0.003])
    return folded


def test_two_folds_at_right_angles_are_not_taken_for_a_half_turn():
    """Two reflections make a rotation: the twice-folded quarter's keypoints agree on a half turn, and
    they outnumber the unmoved quarter's; what the plan grasped is left out of the fit, so the garment
    has not moved."""
    folded = _folded_twice(POINTS)
    rotation, _ = garment_motion(POINTS, folded)
    assert np.isclose(abs(np.degrees(np.arctan2(rotation[1, 0], rotation[0, 0]))), 180.0, atol=5.0)
    carried = {"top left", "bottom left", "bottom middle", "bottom right"}
    rotation, shift = garment_motion(POINTS, folded, carried=carried)
    assert np.allclose(rotation, np.eye(2), atol=1e-6) and np.allclose(shift, 0.0, atol=1e-6)


def test_the_carried_keypoints_are_used_when_too_few_others_remain():
    shifted = _turned(POINTS, 0.0, np.array([0.03, 0.0]))
    carried = set(POINTS) - {"center", "top middle"}
    _, shift = garment_motion(POINTS, shifted, carried=carried)
    assert np.allclose(shift, [0.03, 0.0], atol=1e-6)


def test_a_second_fold_aims_where_the_plan_meant_not_where_the_formula_now_points():
    """Cycle 1 lays the left corners on the vertical midline, moving "top left"; cycle 2 carries the bottom
    right corner to `between("top left", "top right", 0.5)`, which the plan meant as the top middle of the
    flat towel (x = 0), not the midpoint of where the corners lie after the first fold (x = 0.1)."""
    plan = (
        "garment towel\n"
        'grasp("top left", "bottom left")\n'
        'moveto(between("top left", "top right", 0.5), between("bottom left", "bottom right", 0.5))\n'
        "release()\n"
        'grasp("bottom right")\n'
        'moveto(between("top left", "top right", 0.5))\n'
        "release()\n"
    )
    scene = towel()
    result = _run("fold-towel-twice", scene, plan)
    assert [c["kind"] for c in result.cycles] == ["plan", "plan"]
    landed = scene.keypoints["bottom right"]
    assert np.allclose(landed[:2], [0.0, 0.2], atol=0.01), landed
