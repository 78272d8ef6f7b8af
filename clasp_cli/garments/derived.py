"""What the planner and the closed loop know of a category's flat shape, derived from its card's pattern.

A real robot knows its garment categories, not the instance: these are the category's templates, computed
from the outlines of its train instances (the test instances stay unseen), never copied by hand:

- `mean_layout`: each keypoint's mean position in metres about the keypoints' centroid, garment frame
  (x right, y down, the opening toward -y). The closed loop fits it to observed keypoints
  (clasp_cli/loop/flat_estimate.py); an affine fit of it to a flat train mesh's keypoints leaves an RMS
  residual of at most 4.8% of the garment's size (T-shirt 4.0%, trousers 4.8%, skirt 4.7%, towel 0),
  against 6-45% on crumpled piles.
- `outline_order`: the boundary keypoints, clockwise in the image, starting at the first top keypoint:
  the polygon folds act on.
- `normalised_layout`: the mean layout in its keypoints' unit bounding box, against which the card's
  drawing (the planner's nominal garment) is checked.
- `area_factor`: garment area over the area of the polygon through its outline keypoints (sleeves and
  curved hems stick out of that polygon), for judging whether a fit covers what the camera sees.

The train outlines are drawn, not meshed, so all of this costs milliseconds (cached per category).
"""

from __future__ import annotations

from functools import cache

import numpy as np

from clasp_cli.garments.ontology import CARDS, DESCRIPTORS


@cache
def _train_outlines(category: str) -> tuple:
    from clasp_cli.garments.mesh import draw_outline, variants

    return tuple(draw_outline(category, v) for v in variants(category, "train"))


def _polygon_area(xy: np.ndarray) -> float:
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


@cache
def mean_layout(category: str) -> dict[str, tuple[float, float]]:
    """Descriptor -> mean (x, y) in metres about the keypoint centroid, y down the image."""
    names = DESCRIPTORS[category]
    layouts = []
    for outline in _train_outlines(category):
        points = np.array([outline.keypoints[n] for n in names], dtype=float)
        points -= points.mean(axis=0)
        points[:, 1] *= -1  # the pattern's y runs up the image; the layout's down
        layouts.append(points)
    mean = np.mean(layouts, axis=0)
    # to the millimetre, the precision the closed loop's fits were tuned with (the table this replaced)
    return {n: (round(float(x), 3), round(float(y), 3)) for n, (x, y) in zip(names, mean, strict=True)}


@cache
def outline_order(category: str) -> tuple[str, ...]:
    """The outline's keypoints in image-clockwise order, starting at the card's first top keypoint."""
    outline = _train_outlines(category)[0]
    on_boundary = {
        name: i
        for i, p in enumerate(outline.polygon)
        for name, q in outline.keypoints.items()
        if name not in outline.interior and np.allclose(p, q, atol=1e-12)
    }
    # The pattern is counter-clockwise with y up; with the image's y down that reads clockwise reversed.
    ring = [name for name, _ in sorted(on_boundary.items(), key=lambda item: -item[1])]
    start = ring.index(CARDS[category].top[0])
    return tuple(ring[start:] + ring[:start])


@cache
def normalised_layout(category: str) -> dict[str, tuple[float, float]]:
    """Descriptor -> position in the mean layout's keypoint bounding box, [0, 1] x [0, 1], y down."""
    layout = mean_layout(category)
    points = np.array(list(layout.values()))
    low = points.min(axis=0)
    extent = np.maximum(points.max(axis=0) - low, 1e-9)
    return {n: tuple(round(float(c), 6) for c in (np.array(p) - low) / extent) for n, p in layout.items()}


@cache
def area_factor(category: str) -> float:
    """Mean over the train outlines of garment area / area of its outline keypoints' polygon."""
    ring = outline_order(category)
    ratios = [
        _polygon_area(outline.polygon) / _polygon_area(np.array([outline.keypoints[n] for n in ring]))
        for outline in _train_outlines(category)
    ]
    return round(float(np.mean(ratios)), 3)
