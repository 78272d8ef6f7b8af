"""Placing: the garment lies flat inside the open box."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from clasp_cli.metrics._geometry import as_points, rotation_2d
from clasp_cli.metrics.coverage import DEFAULT_CELL, coverage_area
from clasp_cli.metrics.result import MetricResult

DEFAULT_MIN_FLOOR_COVERAGE = 0.5  # of min(floor area, flat garment area): spread out, not a heap
DEFAULT_HEIGHT_LIMIT = 0.05  # m over the floor: a few layers and wrinkles, not a crumpled heap


@dataclass(frozen=True)
class Box:
    """An open box: floor centre (x, y), yaw (radians about z), inner size (w along its x, d along its
    y), wall height, and the floor's height (the table top unless the box has a raised floor)."""

    centre: tuple[float, float]
    inner_size: tuple[float, float]
    wall_height: float
    yaw: float = 0.0
    floor_z: float = 0.0

    def __post_init__(self) -> None:
        if len(self.centre) != 2 or len(self.inner_size) != 2:
            raise ValueError("Box centre and inner_size are 2-D (x, y)")
        if not (min(self.inner_size) > 0 and self.wall_height > 0):
            raise ValueError("Box inner size and wall height must be positive")

    @property
    def floor_area(self) -> float:
        """Inner floor area, m^2."""
        return float(self.inner_size[0] * self.inner_size[1])

    def to_local(self, xy: np.ndarray) -> np.ndarray:
        """World (x, y) (N, 2) in the box frame: origin at the floor centre, axes along the walls."""
        return (xy - np.asarray(self.centre, dtype=float)) @ rotation_2d(self.yaw)


@dataclass(frozen=True, kw_only=True)
class PlaceResult(MetricResult):
    """Placing: share of particles inside the box, floor coverage ratio, tallest point over the floor."""

    inside_fraction: float
    floor_coverage: float
    max_height: float


def place_success(
    points: ArrayLike,
    box: Box,
    particle_radius: float,
    min_floor_coverage: float = DEFAULT_MIN_FLOOR_COVERAGE,
    height_limit: float = DEFAULT_HEIGHT_LIMIT,
    flat_area: float | None = None,
    cell: float = DEFAULT_CELL,
) -> PlaceResult:
    """Placed = every particle inside the box, spread over its floor, and low.

    1. Inside: in the box frame |x| <= w/2, |y| <= d/2, and z <= floor_z + wall_height, for all
       particles (inside_fraction is the share that is).
    2. Spread: floor_coverage = coverage_area clipped to the floor / A, with A = min(floor area,
       flat_area) when the garment's flat coverage is given (a small garment cannot cover a big
       floor), else the floor area; success needs floor_coverage >= min_floor_coverage.
    3. Low: max_height = max z - floor_z <= height_limit.
    """
    pts = as_points(points, dims=(3,))
    local = box.to_local(pts[:, :2])
    w, d = box.inner_size
    height = pts[:, 2] - box.floor_z
    inside = (np.abs(local[:, 0]) <= w / 2) & (np.abs(local[:, 1]) <= d / 2) & (height <= box.wall_height)
    inside_fraction = float(inside.mean())
    covered = coverage_area(local, particle_radius, cell, bounds=(-w / 2, w / 2, -d / 2, d / 2))
    denom = box.floor_area if flat_area is None else min(box.floor_area, flat_area)
    floor_coverage = covered / denom
    max_height = float(height.max())

    if inside_fraction < 1.0:
        reason = f"not inside the box: {1 - inside_fraction:.1%} of the particles are outside it"
    elif floor_coverage < min_floor_coverage:
        reason = (
            f"not spread out: covers {floor_coverage:.1%} of the floor reference "
            f"(need {min_floor_coverage:.0%})"
        )
    elif max_height > height_limit:
        reason = (
            f"not flat: stands {max_height * 100:.1f} cm over the floor (max {height_limit * 100:.1f} cm)"
        )
    else:
        reason = f"placed: inside, covering {floor_coverage:.1%}, {max_height * 100:.1f} cm high"
    return PlaceResult(
        success=inside_fraction == 1.0
        and floor_coverage >= min_floor_coverage
        and max_height <= height_limit,
        reason=reason,
        inside_fraction=inside_fraction,
        floor_coverage=floor_coverage,
        max_height=max_height,
    )
