"""The garment's flat shape fitted to its depth silhouette (clasp_cli/loop/silhouette.py)."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from clasp_cli.garments.mesh import draw_outline, variants
from clasp_cli.loop.silhouette import fit_silhouette

METRES_PER_PX = 0.004  # about the simulated camera's


def _mask(polygon_m: np.ndarray, angle: float, size: int = 200) -> np.ndarray:
    """A top-down mask of a flat outline (metres, pattern frame: y up), turned by `angle`."""
    xy = np.asarray(polygon_m, float) * [1.0, -1.0]
    xy -= xy.mean(axis=0)
    turn = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
    pixels = xy @ turn.T / METRES_PER_PX + size / 2
    mask = np.zeros((size, size), np.uint8)
    cv2.fillPoly(mask, [np.round(pixels * 4).astype(np.int32)], 1, shift=2)
    return mask.astype(bool)


def _area(polygon: np.ndarray) -> float:
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


@pytest.mark.parametrize("category", ["tshirt", "trousers", "towel", "skirt", "dress", "shorts"])
def test_an_unseen_flat_instance_under_any_turn_is_fitted_closely_and_at_its_size(category):
    rng = np.random.default_rng(7)
    for variant in variants(category, "test")[:3]:
        outline = draw_outline(category, variant)
        angle = float(rng.uniform(-np.pi, np.pi))
        fit = fit_silhouette(_mask(outline.polygon, angle), METRES_PER_PX, category)
        assert fit.iou >= 0.9, (variant, fit)
        assert fit.area_m2 == pytest.approx(_area(outline.polygon), rel=0.08)


def test_a_pile_fits_no_outline_of_its_category():
    """A T-shirt bunched into a lumpy pile: its footprint looks like no flat T-shirt."""
    rng = np.random.default_rng(3)
    mask = np.zeros((200, 200), np.uint8)
    for _ in range(6):
        centre = rng.uniform(70, 130, size=2).astype(int)
        cv2.circle(mask, tuple(int(c) for c in centre), int(rng.integers(15, 30)), 1, -1)
    fit = fit_silhouette(mask.astype(bool), METRES_PER_PX, "tshirt")
    assert fit.iou < 0.85


def test_a_folded_tshirt_is_not_read_as_a_flat_one():
    outline = draw_outline("tshirt", variants("tshirt", "test")[0])
    polygon = np.asarray(outline.polygon, float)
    folded = polygon.copy()
    middle = (polygon[:, 1].max() + polygon[:, 1].min()) / 2
    folded[:, 1] = np.where(folded[:, 1] < middle, 2 * middle - folded[:, 1], folded[:, 1])  # hem onto collar
    fit = fit_silhouette(_mask(folded, 0.4), METRES_PER_PX, "tshirt")
    assert fit is not None and fit.iou < 0.85


def test_too_few_pixels_is_no_fit():
    mask = np.zeros((100, 100), bool)
    mask[50:53, 50:53] = True
    assert fit_silhouette(mask, METRES_PER_PX, "towel") is None
