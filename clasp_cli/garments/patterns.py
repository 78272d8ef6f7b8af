"""The sewing-pattern kit: the Outline a garment card's pattern returns, and the helpers patterns use.

Each category's pattern lives on its card (clasp_cli/garments/cards/). An outline is a counter-clockwise
polygon in metres, in the canonical pose of the world frame: lying on the table, the opening (collar,
waist) toward +y (the image top), the garment's image-left side at -x. Every boundary descriptor is a
polygon vertex, so the triangulation puts a mesh vertex exactly on it; interior descriptors (the centres)
are listed separately and inserted as mesh vertices.

Shape parameters are drawn from ranges with a numpy Generator; the ranges keep every instance inside the
default camera's 0.9 m view (rotated ones included) and its angles wide enough to triangulate well.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class Outline:
    """A garment's flat pattern: polygon, descriptor anchor points and the parameters that made it."""

    category: str
    polygon: np.ndarray  # (M, 2) counter-clockwise, no repeated closing vertex
    keypoints: dict[str, tuple[float, float]]  # descriptor -> (x, y); boundary ones are polygon vertices
    interior: tuple[str, ...]  # descriptors inside the polygon (inserted as extra mesh vertices)
    params: dict[str, float] = field(default_factory=dict)


def uniform(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def arc(x0: float, x1: float, y_end: float, sag: float, n: int) -> list[tuple[float, float]]:
    """Points strictly between x0 and x1 of a parabola through (x0, y_end), (x1, y_end) sagging by `sag`
    at the middle (sag > 0 bends toward -y)."""
    pts = []
    for t in np.linspace(0.0, 1.0, n + 2)[1:-1]:
        x = x0 + (x1 - x0) * t
        pts.append((float(x), float(y_end - sag * 4.0 * t * (1.0 - t))))
    return pts


def build_outline(
    category: str,
    points: list[tuple[str | None, tuple[float, float]]],
    interior: dict[str, tuple],
    params: dict[str, float],
) -> Outline:
    """Build an Outline from named/unnamed polygon points (CCW), centring the bounding box at the origin."""
    poly = np.array([p for _, p in points], dtype=float)
    inner = np.array(list(interior.values()), dtype=float).reshape(-1, 2)
    centre = 0.5 * (poly.min(axis=0) + poly.max(axis=0))
    poly -= centre
    inner -= centre
    keypoints = {name: (float(x), float(y)) for (name, _), (x, y) in zip(points, poly, strict=True) if name}
    keypoints.update({name: (float(x), float(y)) for name, (x, y) in zip(interior, inner, strict=True)})
    from clasp_cli.garments.ontology import DESCRIPTORS  # the cards import this kit: look up late

    missing = [name for name in DESCRIPTORS[category] if name not in keypoints]
    if missing:
        raise ValueError(f"the {category} pattern places no point for {', '.join(missing)}")
    ordered = {name: keypoints[name] for name in DESCRIPTORS[category]}
    return Outline(category, poly, ordered, tuple(interior), params)
