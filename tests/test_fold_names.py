"""A towel's names carried through its folds (perception/fold_names.py, observation.CarriedNames)."""

from __future__ import annotations

import numpy as np
import pytest

from clasp_cli.perception.fold_names import SNAP_M, fold_across, snap_to_seen

W, H = 0.4, 0.3  # a towel lying flat, centred at the origin (x right, y up: the image's directions)
TOWEL = {
    "top left": (-W / 2, H / 2), "top right": (W / 2, H / 2),
    "bottom left": (-W / 2, -H / 2), "bottom right": (W / 2, -H / 2),
    "top middle": (0, H / 2), "bottom middle": (0, -H / 2),
    "left middle": (-W / 2, 0), "right middle": (W / 2, 0), "center": (0, 0),
}  # fmt: skip


def _points(layout=TOWEL):
    return {n: np.array([x, y, 0.005]) for n, (x, y) in layout.items()}


def _xy(points, name):
    return points[name][:2]


def test_a_fold_from_left_to_right_lays_the_left_half_on_the_right_and_keeps_the_fold_line():
    towel = _points()
    moves = [
        ("top left", towel["top left"], towel["top right"]),
        ("bottom left", towel["bottom left"], towel["bottom right"]),
    ]
    folded = fold_across(towel, moves)
    for left, right in (
        ("top left", "top right"),
        ("bottom left", "bottom right"),
        ("left middle", "right middle"),
    ):
        assert _xy(folded, left) == pytest.approx(_xy(towel, right))
    for name in ("top right", "bottom right", "right middle", "top middle", "bottom middle", "center"):
        assert _xy(folded, name) == pytest.approx(_xy(towel, name))  # on the far side, or on the crease


def test_a_diagonal_fold_mirrors_the_grasped_corner_onto_the_opposite_one():
    towel = _points({**TOWEL, "top left": (-0.15, 0.15), "bottom right": (0.15, -0.15),
                     "top right": (0.15, 0.15), "bottom left": (-0.15, -0.15)})  # fmt: skip
    folded = fold_across(towel, [("top left", towel["top left"], towel["bottom right"])])
    assert _xy(folded, "top left") == pytest.approx(_xy(towel, "bottom right"))
    assert _xy(folded, "top right") == pytest.approx(_xy(towel, "top right"))  # on the crease
    assert _xy(folded, "bottom right") == pytest.approx(_xy(towel, "bottom right"))


def test_no_moves_or_moves_that_go_nowhere_leave_the_points():
    towel = _points()
    assert all(np.array_equal(fold_across(towel, [])[n], towel[n]) for n in towel)
    still = [("center", towel["center"], towel["center"])]
    assert all(np.array_equal(fold_across(towel, still)[n], towel[n]) for n in towel)


def test_predicted_points_take_the_nearest_seen_point_of_any_name_within_the_snap_radius():
    predicted = {"a": np.array([0.0, 0.0, 0.0]), "b": np.array([0.2, 0.0, 0.0])}
    seen = {"x": np.array([0.01, 0.01, 0.01]), "y": np.array([0.2 + 2 * SNAP_M, 0.0, 0.0])}
    out, snapped = snap_to_seen(predicted, seen)
    assert snapped == {"a"} and np.array_equal(out["a"], seen["x"])
    assert np.array_equal(out["b"], predicted["b"])  # nothing seen near it: the prediction stands


class _Camera:
    """A top-down camera over the origin, 2 mm a pixel."""

    camera_height, fx, fy, width, height = 1.0, 500.0, 500.0, 300, 300

    def project(self, points):
        p = np.asarray(points, float).reshape(-1, 3)
        return np.stack([150 + p[:, 0] * 500.0, 150 - p[:, 1] * 500.0], axis=1)

    def backproject(self, u, v, depth):
        u, v = np.asarray(u, float), np.asarray(v, float)
        return np.stack([(u - 150) / 500.0, (150 - v) / 500.0, 1.0 - np.asarray(depth, float)], axis=-1)


def _look(points: dict[str, np.ndarray], mask: np.ndarray):
    from clasp_cli.dsl.keypoints import Keypoint, KeypointSet
    from clasp_cli.observation import Observation

    camera = _Camera()
    uv = camera.project(np.array(list(points.values())))
    keypoints = KeypointSet(
        garment="towel",
        image_size=(300, 300),
        keypoints={
            n: Keypoint(u=float(u), v=float(v), visible=True, score=0.8)
            for n, (u, v) in zip(points, uv, strict=True)
        },
    )
    depth = np.where(mask, 0.995, 1.0)
    return Observation(depth, keypoints, dict(points), camera)


def test_a_folded_towels_look_is_named_by_where_the_fold_took_each_point_not_by_the_network():
    from clasp_cli.observation import CarriedNames

    towel = _points()
    mask = np.zeros((300, 300), bool)
    mask[75:226, 50:251] = True  # the spread towel, 0.4 x 0.3 m
    carried = CarriedNames()
    first = _look(towel, mask)
    assert carried.name(first, spread=True, mask=mask) is first  # a spread look starts the chain
    carried.after_cycle(
        [
            ("top left", towel["top left"], towel["top right"]),
            ("bottom left", towel["bottom left"], towel["bottom right"]),
        ]
    )
    # The network names the folded towel (the right half) as a towel of its own: its "bottom middle" is
    # the middle of the folded towel's bottom edge, its "bottom left" the fold's end.
    half = {"top left": (0, H / 2), "top right": (W / 2, H / 2), "bottom left": (0, -H / 2),
            "bottom right": (W / 2, -H / 2), "top middle": (W / 4, H / 2), "bottom middle": (W / 4, -H / 2),
            "left middle": (0, 0), "right middle": (W / 2, 0), "center": (W / 4, 0)}  # fmt: skip
    folded_mask = np.zeros((300, 300), bool)
    folded_mask[75:226, 150:251] = True
    named = carried.name(_look(_points(half), folded_mask), spread=False, mask=folded_mask)
    assert _xy(named.points, "bottom middle") == pytest.approx((0.0, -H / 2), abs=0.005)  # the fold's end
    assert _xy(named.points, "bottom left") == pytest.approx((W / 2, -H / 2), abs=0.005)  # on bottom right
    assert _xy(named.points, "center") == pytest.approx((0.0, 0.0), abs=0.005)
    assert set(named.visible()) == set(TOWEL)
    # a cycle that is no fold (no moves) ends the chain: the next look keeps the network's names
    carried.after_cycle([])
    look = _look(_points(half), folded_mask)
    assert carried.name(look, spread=False, mask=folded_mask) is look


def test_the_networks_own_point_of_a_name_is_taken_where_it_agrees_with_the_prediction():
    """A garment named by its pattern (a T-shirt): where the network's point of the predicted name lies
    near the prediction it is the network's place that is kept, even with another name's point nearer."""
    predicted = {"left hem": np.array([0.10, -0.20, 0.0])}
    seen = {"left hem": np.array([0.14, -0.20, 0.0]), "right hem": np.array([0.11, -0.20, 0.0])}
    out, snapped = snap_to_seen(predicted, seen)
    assert snapped == {"left hem"} and np.array_equal(out["left hem"], seen["left hem"])


def test_a_look_with_no_cycle_reported_since_the_last_ends_the_chain_and_a_still_cycle_keeps_it():
    """Names are carried only through what the robot reported: a look after an unreported move (a gym
    step, a snag) keeps the network's names; a grasp that found no cloth moved nothing."""
    from clasp_cli.observation import CarriedNames

    towel = _points()
    mask = np.zeros((300, 300), bool)
    mask[75:226, 50:251] = True
    shifted = {n: p + [0.1, 0.0, 0.0] for n, p in towel.items()}  # moved by something unreported
    carried = CarriedNames()
    carried.name(_look(towel, mask), spread=True, mask=mask)
    carried.held_still()
    kept = carried.name(_look(shifted, mask), spread=False, mask=mask)
    assert kept.points.keys() == towel.keys() and kept.keypoints.keypoints["center"].score < 0.8  # carried
    look = _look(shifted, mask)
    assert carried.name(look, spread=False, mask=mask) is look and carried.points is None


def test_a_sleeve_folded_onto_the_body_moves_the_sleeve_alone():
    """Where every grasp holds a point of one limb (a T-shirt's sleeve), the limb turns at its seam: the
    shoulders and armpits past the halfway line stay where they are."""
    shirt = {
        "left sleeve": np.array([-0.30, 0.15, 0.0]), "left shoulder": np.array([-0.20, 0.20, 0.0]),
        "left armpit": np.array([-0.14, 0.05, 0.0]), "center": np.array([0.0, 0.0, 0.0]),
    }  # fmt: skip
    target = np.array([-0.05, 0.05, 0.0])
    tucked = fold_across(shirt, [("left sleeve", shirt["left sleeve"], target)], limbs={"left sleeve": 1})
    assert _xy(tucked, "left sleeve") == pytest.approx(target[:2])
    for name in ("left shoulder", "left armpit", "center"):
        assert np.array_equal(tucked[name], shirt[name])
    as_a_sheet = fold_across(shirt, [("left sleeve", shirt["left sleeve"], target)])
    assert not np.allclose(as_a_sheet["left shoulder"], shirt["left shoulder"])  # what the limb rule avoids


def test_a_flat_look_whose_outline_names_disagree_with_the_running_chain_does_not_restart_it():
    """A T-shirt with both sleeves tucked fits its outline as a flat shirt, but nearly a rectangle, the
    outline may lie end for end: where most of its names are far from the chain's predictions the chain
    goes on (the look is named by the predictions); where they agree it starts afresh."""
    from clasp_cli.observation import CarriedNames
    from clasp_cli.perception.fold_names import agrees_with

    towel = _points()
    turned = {n: towel[m] for n, m in zip(towel, reversed(list(towel)), strict=True)}  # end for end
    assert agrees_with(towel, towel) and not agrees_with(towel, turned)
    mask = np.zeros((300, 300), bool)
    mask[75:226, 50:251] = True
    carried = CarriedNames()
    carried.name(_look(towel, mask), spread=True, mask=mask)
    carried.held_still()
    named = carried.name(_look(turned, mask), spread=True, mask=mask)
    for name in towel:
        assert _xy(named.points, name) == pytest.approx(_xy(towel, name), abs=0.005)
    carried.held_still()
    again = _look(towel, mask)
    assert carried.name(again, spread=True, mask=mask) is again  # agreeing: a fresh start, as seen


def test_a_keypoint_the_chain_does_not_hold_keeps_the_networks_place():
    """A keypoint unseen on the flat look that started the chain is not carried: the folded look keeps
    the network's point for it, and every keypoint the network gave is still there."""
    from clasp_cli.observation import CarriedNames

    towel = _points()
    mask = np.zeros((300, 300), bool)
    mask[75:226, 50:251] = True
    first = _look(towel, mask)
    first.keypoints.keypoints["center"] = first.keypoints.keypoints["center"].model_copy(
        update={"visible": False}
    )
    carried = CarriedNames()
    carried.name(first, spread=True, mask=mask)
    carried.held_still()
    look = _look(towel, mask)
    named = carried.name(look, spread=False, mask=mask)
    assert list(named.keypoints.keypoints) == list(look.keypoints.keypoints)
    assert named.keypoints.keypoints["center"] == look.keypoints.keypoints["center"]
