"""Hanging: the garment hangs from the bar, touching nothing below.

Evaluate after the garment has been released and held still for a settling period (the caller
settles the simulation): a garment still sliding off the bar would pass a snapshot test.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from clasp_cli.metrics._geometry import as_points
from clasp_cli.metrics.result import MetricResult

DEFAULT_CLEARANCE = 0.01  # m above the table every particle must stay: no part on the ground
DEFAULT_BAND = 0.02  # m above the bar's surface a supporting particle may lie (collision margin + a node)
DEFAULT_MAX_COM_OFFSET = 0.1  # m from the bar's vertical plane for the centre of mass: hung, not propped


@dataclass(frozen=True)
class Hanger:
    """A straight bar: centre (x, y, z), unit direction, length and radius, metres."""

    centre: tuple[float, float, float]
    direction: tuple[float, float, float]
    length: float
    radius: float

    def __post_init__(self) -> None:
        c = np.asarray(self.centre, dtype=float)
        d = np.asarray(self.direction, dtype=float)
        if c.shape != (3,) or d.shape != (3,) or not (np.all(np.isfinite(c)) and np.all(np.isfinite(d))):
            raise ValueError("Hanger centre and direction must be finite 3-D vectors")
        horizontal = np.hypot(d[0], d[1])
        if horizontal < 1e-9:
            raise ValueError("a vertical bar hangs nothing: the direction needs a horizontal part")
        if not (self.length > 0 and self.radius > 0):
            raise ValueError("Hanger length and radius must be positive")
        object.__setattr__(self, "centre", tuple(c.tolist()))
        object.__setattr__(self, "direction", tuple((d / np.linalg.norm(d)).tolist()))

    @classmethod
    def from_yaw(cls, centre: tuple[float, float, float], yaw: float, length: float, radius: float) -> Hanger:
        """A horizontal bar at `yaw` radians from +x about the vertical (as scene files give it)."""
        return cls(centre, (float(np.cos(yaw)), float(np.sin(yaw)), 0.0), length, radius)


@dataclass(frozen=True, kw_only=True)
class HangResult(MetricResult):
    """Hanging: min_height over the table, support by the bar, centre-of-mass placement."""

    min_height: float
    supported: bool
    support_particles: int
    com_offset: float
    com_below_bar: bool


def hang_success(
    points: ArrayLike,
    hanger: Hanger,
    table_z: float = 0.0,
    clearance: float = DEFAULT_CLEARANCE,
    band: float = DEFAULT_BAND,
    max_com_offset: float = DEFAULT_MAX_COM_OFFSET,
    min_support: int = 1,
) -> HangResult:
    """Hung = nothing touches the table, the bar carries the garment, and the garment hangs below it.

    1. Clear of the table: min_i z_i - table_z > clearance.
    2. Supported: at least `min_support` particles lie on the upper half of the bar within `band` of
       its surface: |s| <= length/2 along the bar, distance to the axis <= radius + band, and above
       the axis (the radial vector points up).
    3. Hanging, not resting elsewhere: the centre of mass (particles weigh alike) is below the bar's
       axis and within `max_com_offset` of the vertical plane through the bar.
    """
    pts = as_points(points, dims=(3,))
    c = np.asarray(hanger.centre)
    d = np.asarray(hanger.direction)
    rel = pts - c
    s = rel @ d
    radial = rel - s[:, None] * d
    on_bar = (
        (np.abs(s) <= hanger.length / 2)
        & (np.linalg.norm(radial, axis=1) <= hanger.radius + band)
        & (radial[:, 2] > 0)
    )
    n_support = int(on_bar.sum())
    supported = n_support >= min_support

    min_height = float(pts[:, 2].min() - table_z)
    plane_normal = np.cross(d, [0.0, 0.0, 1.0])
    plane_normal /= np.linalg.norm(plane_normal)
    com = pts.mean(axis=0)
    com_offset = float(abs((com - c) @ plane_normal))
    com_below = bool(com[2] < c[2])

    if min_height <= clearance:
        touching = int(np.sum(pts[:, 2] - table_z <= clearance))
        reason = (
            f"touching the table: {touching} particles within {clearance * 100:.1f} cm of it "
            f"(lowest {min_height * 100:.1f} cm above it)"
        )
    elif not supported:
        reason = (
            f"not on the hanger: {n_support} particles within {band * 100:.1f} cm above the bar "
            f"(need {min_support})"
        )
    elif not com_below:
        reason = "resting on top of the bar, not hanging from it: centre of mass above the bar"
    elif com_offset > max_com_offset:
        reason = (
            f"not hanging from the bar: centre of mass {com_offset * 100:.1f} cm from the bar's vertical "
            f"plane (max {max_com_offset * 100:.1f} cm)"
        )
    else:
        reason = f"hung: {n_support} particles on the bar, lowest {min_height * 100:.1f} cm above the table"
    return HangResult(
        success=min_height > clearance and supported and com_below and com_offset <= max_com_offset,
        reason=reason,
        min_height=min_height,
        supported=supported,
        support_particles=n_support,
        com_offset=com_offset,
        com_below_bar=com_below,
    )
