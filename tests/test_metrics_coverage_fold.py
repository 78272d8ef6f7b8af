"""Coverage and folding criteria on hand-made particle sets."""

from __future__ import annotations

import math

import numpy as np
import pytest

from clasp_cli.metrics import (
    FoldLine,
    coverage_area,
    flatten_success,
    fold_error,
    fold_error_symmetric,
    fold_success,
    fold_target,
    garment_size,
    mirror_permutation,
    normalized_coverage,
    particle_radius_for,
)

Z0 = 0.003  # the simulated cloth rests one collision margin above the table
T = 0.005  # layer thickness used in these tests


def sheet(n: int = 24, side: float = 0.4, z: float = Z0) -> np.ndarray:
    """A flat square sheet of n x n particles centred on the origin (even n: none on the centre lines)."""
    u = np.linspace(-side / 2, side / 2, n)
    x, y = np.meshgrid(u, u, indexing="ij")
    return np.stack([x.ravel(), y.ravel(), np.full(n * n, z)], axis=1)


def rigid(points: np.ndarray, angle: float, shift: tuple[float, float]) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    out = points.copy()
    out[:, :2] = points[:, :2] @ np.array([[c, s], [-s, c]]) + np.asarray(shift)
    return out


FLAT = sheet()
R = particle_radius_for(FLAT)
LEFT_TO_RIGHT = FoldLine(p=(0.0, -1.0), q=(0.0, 1.0), moving_side=(-1.0, 0.0))
RIGHT_TO_LEFT = FoldLine(p=(0.0, -1.0), q=(0.0, 1.0), moving_side=(1.0, 0.0))
BOTTOM_TO_TOP = FoldLine(p=(-1.0, 0.0), q=(1.0, 0.0), moving_side=(0.0, -1.0))


# --- coverage -------------------------------------------------------------------------------------


def test_radius_leaves_no_holes_in_the_flat_sheet():
    spacing = 0.4 / 23
    assert R == pytest.approx(0.75 * spacing)
    assert R > spacing / math.sqrt(2)


def test_single_disc_and_square_areas_match_geometry():
    assert coverage_area(np.array([[0.0123, -0.0456, 0.0]]), 0.05) == pytest.approx(
        math.pi * 0.05**2, rel=0.03
    )
    # A dense square of side a, each point a disc of radius r: the rounded square (a + 2r)^2 - (4 - pi) r^2.
    dense = sheet(n=81, side=0.2)
    r = 0.01
    assert coverage_area(dense, r) == pytest.approx((0.2 + 2 * r) ** 2 - (4 - math.pi) * r**2, rel=0.02)


def test_flat_sheet_has_normalized_coverage_one_wherever_it_lies():
    assert normalized_coverage(FLAT, FLAT, R) == 1.0
    moved = rigid(FLAT, 0.7, (0.3123, -0.1777))
    assert normalized_coverage(moved, FLAT, R) == pytest.approx(1.0, abs=0.02)
    assert normalized_coverage(FLAT[:, :2], FLAT, R) == 1.0  # (N, 2) works as well as (N, 3)


def test_sheet_folded_in_half_covers_about_half():
    half = fold_target(FLAT, [LEFT_TO_RIGHT], T)
    # Slightly over 0.5: the disc rim along the outline does not halve with the area.
    assert 0.5 <= normalized_coverage(half, FLAT, R) < 0.56
    quarter = fold_target(FLAT, [LEFT_TO_RIGHT, BOTTOM_TO_TOP], T)
    assert 0.25 <= normalized_coverage(quarter, FLAT, R) < 0.31


def test_crumpled_blob_covers_little():
    rng = np.random.default_rng(0)
    d = rng.normal(size=(len(FLAT), 3))
    blob = 0.05 * d / np.linalg.norm(d, axis=1, keepdims=True) * rng.uniform(0, 1, (len(FLAT), 1)) ** (1 / 3)
    blob += [0.1, 0.0, 0.06]
    assert normalized_coverage(blob, FLAT, R) < 0.1


def test_bounds_clip_the_counted_area():
    full = coverage_area(FLAT, R)
    right_half = coverage_area(FLAT, R, bounds=(0.0, 1.0, -1.0, 1.0))
    assert right_half == pytest.approx(full / 2, rel=0.01)


def test_flatten_success_reports_ratio_and_reason():
    ok = flatten_success(FLAT, FLAT, R)
    assert ok.success and ok.values["normalized_coverage"] == 1.0 and "flat enough" in ok.reason
    folded = flatten_success(fold_target(FLAT, [LEFT_TO_RIGHT], T), FLAT, R)
    assert not folded.success and "not flat enough" in folded.reason
    assert set(folded.values) == {"normalized_coverage", "coverage", "flat_coverage"}


def test_coverage_rejects_bad_input():
    with pytest.raises(ValueError, match="positive"):
        coverage_area(FLAT, 0.0)
    with pytest.raises(ValueError, match="NaN"):
        coverage_area(np.array([[np.nan, 0.0, 0.0]]), 0.01)


# --- fold target ----------------------------------------------------------------------------------


def test_left_to_right_fold_puts_everything_on_the_right_in_two_layers():
    target = fold_target(FLAT, [LEFT_TO_RIGHT], T)
    moved = FLAT[:, 0] < 0
    assert np.all(target[:, 0] > 0)
    np.testing.assert_allclose(target[~moved], FLAT[~moved])  # the right half stays
    np.testing.assert_allclose(target[moved, 2], Z0 + T)  # the left half lies one layer up
    # Each moved particle lands exactly on a right-half particle: two full layers, one above the other.
    on_top = {tuple(np.round(p[:2], 9)) for p in target[moved]}
    below = {tuple(np.round(p[:2], 9)) for p in target[~moved]}
    assert on_top == below


def test_second_fold_turns_the_stack_over():
    target = fold_target(FLAT, [LEFT_TO_RIGHT, BOTTOM_TO_TOP], T)
    np.testing.assert_allclose(sorted(set(np.round(target[:, 2], 9))), Z0 + T * np.arange(4))
    # A particle from the first fold's top layer, moved by the second fold, ends in layer 2 (it
    # touches the stack); one from the bottom layer ends on top (layer 3): the layer order reverses.
    top_then_moved = (FLAT[:, 0] < 0) & (FLAT[:, 1] < 0)
    bottom_then_moved = (FLAT[:, 0] > 0) & (FLAT[:, 1] < 0)
    np.testing.assert_allclose(target[top_then_moved, 2], Z0 + 2 * T)
    np.testing.assert_allclose(target[bottom_then_moved, 2], Z0 + 3 * T)
    assert np.all(target[:, :2] > 0)


def test_diagonal_fold_reflects_across_the_line():
    diagonal = FoldLine(p=(-0.2, -0.2), q=(0.2, 0.2), moving_side=(0.1, -0.1))
    target = fold_target(FLAT, [diagonal], T)
    moved = FLAT[:, 0] > FLAT[:, 1] + 1e-9
    np.testing.assert_allclose(target[moved, :2], FLAT[moved][:, [1, 0]], atol=1e-12)  # (x, y) -> (y, x)
    np.testing.assert_allclose(target[~moved], FLAT[~moved])  # the diagonal itself and the other side stay


def test_fold_line_validation():
    with pytest.raises(ValueError, match="distinct"):
        FoldLine((0, 0), (0, 0), (1, 0))
    with pytest.raises(ValueError, match="picks no side"):
        FoldLine((0, 0), (1, 0), (0.5, 0.0))


# --- fold error -----------------------------------------------------------------------------------

SIZE = garment_size(FLAT)
HALF = fold_target(FLAT, [LEFT_TO_RIGHT], T)


def test_size_is_the_flat_bounding_box_diagonal():
    assert SIZE == pytest.approx(0.4 * math.sqrt(2))


def test_perfect_fold_scores_zero_even_moved_rigidly_on_the_table():
    assert fold_error(HALF, HALF, SIZE) == 0.0
    moved = rigid(HALF, 2.1, (0.35, -0.2))
    assert fold_error(moved, HALF, SIZE) < 1e-12
    # Without alignment the displacement counts.
    assert fold_error(moved, HALF, SIZE, align=False) > 0.3


def test_unfolded_sheet_is_far_from_the_half_fold():
    assert fold_error(FLAT, HALF, SIZE) > 0.15
    assert not fold_success(FLAT, HALF, SIZE).success


def test_error_grows_with_noise_and_threshold_decides():
    rng = np.random.default_rng(1)
    small = HALF + rng.normal(scale=0.003, size=HALF.shape)
    large = HALF + rng.normal(scale=0.05, size=HALF.shape)
    e_small, e_large = fold_error(small, HALF, SIZE), fold_error(large, HALF, SIZE)
    assert e_small < 0.01 < 0.05 < e_large
    result = fold_success(small, HALF, SIZE)
    assert result.success and result.values == {"error": pytest.approx(e_small)}


def test_mirror_permutation_maps_each_particle_to_its_mirror_image():
    perm = mirror_permutation(FLAT, axis=0)
    np.testing.assert_array_equal(perm[perm], np.arange(len(FLAT)))
    np.testing.assert_allclose(FLAT[perm, 0], -FLAT[:, 0], atol=1e-12)
    np.testing.assert_allclose(FLAT[perm, 1], FLAT[:, 1], atol=1e-12)


def test_mirror_permutation_refuses_an_asymmetric_mesh():
    lopsided = FLAT[~((FLAT[:, 0] < -0.1) & (FLAT[:, 1] < -0.1))]
    with pytest.raises(ValueError, match="not mirror-symmetric"):
        mirror_permutation(lopsided, axis=0)


def test_mirrored_fold_counts_with_the_symmetry():
    mirrored_fold = rigid(fold_target(FLAT, [RIGHT_TO_LEFT], T), 0.4, (0.1, 0.05))
    assert fold_error(mirrored_fold, HALF, SIZE) > 0.1  # particle for particle it is the wrong fold
    perm = mirror_permutation(FLAT, axis=0)
    assert fold_error_symmetric(mirrored_fold, HALF, SIZE, [perm]) < 1e-9
    assert fold_success(mirrored_fold, HALF, SIZE, symmetries=[perm]).success
    # The symmetry does not excuse a genuinely different fold.
    bottom_up = fold_target(FLAT, [BOTTOM_TO_TOP], T)
    assert fold_error_symmetric(bottom_up, HALF, SIZE, [perm]) > 0.05


def test_symmetries_must_be_permutations():
    with pytest.raises(ValueError, match="not a permutation"):
        fold_error_symmetric(HALF, HALF, SIZE, [np.zeros(len(HALF), dtype=int)])
