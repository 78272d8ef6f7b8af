"""Hanging and placing criteria on hand-made particle sets."""

from __future__ import annotations

import math

import numpy as np
import pytest

from clasp_cli.metrics import Box, Hanger, MetricResult, coverage_area, hang_success, place_success

BAR = Hanger(centre=(0.0, 0.0, 0.5), direction=(1.0, 0.0, 0.0), length=0.7, radius=0.01)
GAP = 0.003  # cloth rests one collision margin off surfaces


def draped(n: int = 24, side: float = 0.4, hanger: Hanger = BAR, shift: float = 0.0) -> np.ndarray:
    """A square sheet hung over a bar along x: over the top, then straight down on both sides.

    `shift` moves the sheet's middle off the bar's top (more cloth on the +y side).
    """
    u = np.linspace(-side / 2, side / 2, n)  # along the bar
    v = np.linspace(-side / 2, side / 2, n) + shift  # arc length across it, 0 on the bar's top
    r = hanger.radius + GAP
    quarter = math.pi / 2 * r
    cx, cy, cz = hanger.centre
    rows = []
    for vi in v:
        if abs(vi) <= quarter:
            y, z = r * math.sin(vi / r), cz + r * math.cos(vi / r)
        else:
            y, z = math.copysign(r, vi), cz - (abs(vi) - quarter)
        rows.append(np.stack([cx + u, np.full(n, cy + y), np.full(n, z)], axis=1))
    return np.concatenate(rows)


def flat(n: int = 24, side: float = 0.4, centre=(0.0, 0.0), z: float = GAP, angle: float = 0.0) -> np.ndarray:
    u = np.linspace(-side / 2, side / 2, n)
    x, y = np.meshgrid(u, u, indexing="ij")
    c, s = math.cos(angle), math.sin(angle)
    xy = np.stack([x.ravel(), y.ravel()], axis=1) @ np.array([[c, s], [-s, c]]) + centre
    return np.column_stack([xy, np.full(len(xy), z)])


# --- hanging --------------------------------------------------------------------------------------


def test_sheet_draped_over_the_bar_is_hung():
    result = hang_success(draped(), BAR)
    assert result.success, result.reason
    assert result.supported and result.support_particles >= 24
    assert result.min_height == pytest.approx(0.5 - (0.2 - math.pi / 2 * 0.013), abs=0.01)
    assert isinstance(result, MetricResult) and result.values["supported"] == 1.0


def test_asymmetric_drape_still_hangs_and_yawed_bars_work():
    assert hang_success(draped(shift=0.06), BAR).success
    yawed = Hanger.from_yaw((0.2, 0.1, 0.45), math.pi / 2, 0.7, 0.01)
    sheet = draped(hanger=Hanger((0.0, 0.0, 0.45), (1.0, 0.0, 0.0), 0.7, 0.01))
    sheet = np.column_stack([0.2 - sheet[:, 1], 0.1 + sheet[:, 0], sheet[:, 2]])  # rotate 90 deg onto it
    assert hang_success(sheet, yawed).success


def test_sheet_on_the_floor_beside_the_hanger_fails_on_table_contact():
    result = hang_success(flat(centre=(0.0, 0.5)), BAR)
    assert not result.success
    assert "touching the table" in result.reason
    assert result.min_height == pytest.approx(GAP)


def test_draped_sheet_too_long_for_the_bar_touches_the_table():
    long_sheet = draped(n=40, side=1.2)
    result = hang_success(long_sheet, BAR)
    assert not result.success and result.supported and "touching the table" in result.reason


def test_sheet_held_at_bar_height_far_from_the_bar_fails_unsupported():
    held = flat(side=0.4)
    held = np.column_stack(
        [held[:, 0], np.full(len(held), 0.5), 0.5 - (held[:, 1] + 0.2)]
    )  # hangs in the air
    result = hang_success(held, BAR)
    assert not result.success and not result.supported
    assert "not on the hanger" in result.reason


def test_sheet_lying_on_top_of_the_bar_is_not_hanging():
    plank = flat(centre=(0.0, 0.15), z=0.5 + 0.01 + GAP)  # balanced on the bar, sticking out sideways
    result = hang_success(plank, BAR)
    assert not result.success and result.supported and not result.com_below_bar
    assert "on top of the bar" in result.reason


def test_sheet_hooked_on_the_bar_but_lying_on_something_else_fails_on_its_centre_of_mass():
    hook = draped(n=24, side=0.1)  # a strip over the bar...
    ramp = flat(n=24, side=0.4, centre=(0.0, 0.35), z=0.2)  # ...the rest lying on a shelf beside it
    result = hang_success(np.concatenate([hook, ramp]), BAR)
    assert not result.success and result.supported and result.com_offset > 0.1
    assert "centre of mass" in result.reason


def test_hanger_validation():
    with pytest.raises(ValueError, match="vertical"):
        Hanger((0, 0, 0.5), (0, 0, 1), 0.7, 0.01)
    assert Hanger((0, 0, 0.5), (2.0, 0.0, 0.0), 0.7, 0.01).direction == (1.0, 0.0, 0.0)


# --- placing --------------------------------------------------------------------------------------

BOX = Box(centre=(0.5, 0.2), inner_size=(0.45, 0.45), wall_height=0.12, yaw=0.3)
SHEET = flat(n=18, side=0.3)
R = 0.013
FLAT_AREA = coverage_area(SHEET, R)


def in_box(points: np.ndarray, box: Box = BOX, dx: float = 0.0) -> np.ndarray:
    """Points given in the box frame, put into the world."""
    c, s = math.cos(box.yaw), math.sin(box.yaw)
    xy = (points[:, :2] + [dx, 0.0]) @ np.array([[c, s], [-s, c]]) + box.centre
    return np.column_stack([xy, points[:, 2] + box.floor_z])


def test_sheet_lying_flat_inside_the_box_is_placed():
    result = place_success(in_box(SHEET), BOX, R, flat_area=FLAT_AREA)
    assert result.success, result.reason
    assert result.inside_fraction == 1.0
    assert result.floor_coverage == pytest.approx(1.0, abs=0.03)
    assert result.max_height == pytest.approx(GAP)


def test_sheet_half_outside_fails():
    result = place_success(in_box(SHEET, dx=0.3), BOX, R, flat_area=FLAT_AREA)
    assert not result.success and "not inside" in result.reason
    assert 0.2 < result.inside_fraction < 0.7


def test_the_box_yaw_matters():
    box = Box(centre=(0.0, 0.0), inner_size=(0.42, 0.22), wall_height=0.12, yaw=0.5)
    strip = flat(n=12, side=0.2)
    strip[:, 0] *= 2.0  # 0.4 m x 0.2 m
    assert place_success(in_box(strip, box), box, R).success
    assert not place_success(strip, box, R).success  # unrotated, its corners poke through the walls


def test_crumpled_heap_fails_on_spread():
    rng = np.random.default_rng(0)
    d = rng.normal(size=(len(SHEET), 3))
    heap = 0.04 * d / np.linalg.norm(d, axis=1, keepdims=True) + [0.0, 0.0, 0.045]
    result = place_success(in_box(heap), BOX, R, flat_area=FLAT_AREA)
    assert not result.success and "not spread out" in result.reason


def test_sheet_with_a_tall_ridge_fails_on_height():
    ridge = SHEET.copy()
    ridge[:, 2] += 0.08 * np.exp(-(ridge[:, 0] ** 2) / 0.001)
    result = place_success(in_box(ridge), BOX, R, flat_area=FLAT_AREA)
    assert result.floor_coverage > 0.5
    assert not result.success and "not flat" in result.reason
    assert result.max_height == pytest.approx(ridge[:, 2].max())  # measured from the floor (z = 0 here)


def test_sheet_standing_above_the_walls_is_not_inside():
    standing = np.column_stack([SHEET[:, 0], np.zeros(len(SHEET)), SHEET[:, 1] + 0.15])  # 0 to 0.3 m up
    result = place_success(in_box(standing), BOX, R, height_limit=1.0, min_floor_coverage=0.0)
    assert not result.success and result.inside_fraction < 1.0


def test_floor_reference_is_the_floor_without_a_flat_area():
    small = place_success(in_box(SHEET), BOX, R)  # 0.3 m sheet on a 0.45 m floor: under half of it
    assert small.floor_coverage == pytest.approx(FLAT_AREA / BOX.floor_area, rel=1e-9)
    assert set(small.values) == {"inside_fraction", "floor_coverage", "max_height"}


def test_a_raised_floor_counts_heights_from_the_floor():
    box = Box(centre=(0.0, 0.0), inner_size=(0.45, 0.45), wall_height=0.12, floor_z=0.02)
    result = place_success(in_box(SHEET, box), box, R, flat_area=FLAT_AREA)
    assert result.success and result.max_height == pytest.approx(GAP)
