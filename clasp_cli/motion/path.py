"""Geometric paths through waypoints: what to follow, before any timing.

Two shapes, because primitives need both:

- "linear" (default): straight segments between waypoints, each timed on its own from rest to rest.
  Approach, descend, grasp, lift and carry moves are straight lines in the primitives; stopping at
  each corner keeps the gripper exactly on them (deviation 0) at the cost of time.
- "spline": one cubic spline through all waypoints (toppra.SplineInterpolator), timed in one piece,
  so the gripper does not stop at interior waypoints. A cubic through sharp corners overshoots (a
  descend-then-lift on one vertical line bulges sideways and dips below the lowest waypoint), so
  `densify` inserts points along each segment: the spline then hugs the polyline and bends only near
  the corners. `max_deviation()` reports how far it strays; docs/motion.md lists measured values.

The path parameter s is the cumulative chord length (metres for Cartesian paths), so ds/dt is the
speed along the polyline. Paths have any dimension d: a joint-space path uses the same class.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import toppra
from numpy.typing import ArrayLike

from clasp_cli.motion.errors import InfeasibleMotion

PathMode = Literal["linear", "spline"]
PATH_MODES: tuple[str, ...] = ("linear", "spline")

# Consecutive waypoints closer than this are one waypoint: a zero-length segment has no direction
# and makes the chord-length parameter stall, which splines and TOPP-RA both reject.
DUPLICATE_TOLERANCE = 1e-6


def dedupe_waypoints(waypoints: ArrayLike, tolerance: float = DUPLICATE_TOLERANCE) -> np.ndarray:
    """Waypoints (K, d) without consecutive repeats (within `tolerance`); at least one row stays."""
    wp = np.asarray(waypoints, dtype=float)
    if wp.ndim == 1:
        wp = wp[None, :]
    if wp.ndim != 2 or wp.shape[0] == 0 or wp.shape[1] == 0:
        raise InfeasibleMotion(f"waypoints must have shape (K, d) with K, d >= 1, got {wp.shape}")
    if not np.all(np.isfinite(wp)):
        raise InfeasibleMotion("waypoints contain NaN or infinite coordinates")
    keep = [0]
    for i in range(1, len(wp)):
        if np.linalg.norm(wp[i] - wp[keep[-1]]) > tolerance:
            keep.append(i)
    return wp[keep]


def _densify(waypoints: np.ndarray, spacing: float) -> np.ndarray:
    """Insert evenly spaced points on each segment so no two consecutive points are over `spacing` apart."""
    out = [waypoints[:1]]
    for a, b in zip(waypoints[:-1], waypoints[1:], strict=True):
        n = max(1, int(np.ceil(np.linalg.norm(b - a) / spacing)))
        seg = a + np.linspace(0.0, 1.0, n + 1)[1:, None] * (b - a)
        seg[-1] = b  # the waypoint itself, not a + 1.0 * (b - a) with its rounding
        out.append(seg)
    return np.concatenate(out)


def _point_to_polyline(points: np.ndarray, polyline: np.ndarray) -> np.ndarray:
    """Distance of each point (M, d) to the polyline (K, d)."""
    if len(polyline) == 1:
        return np.linalg.norm(points - polyline[0], axis=1)
    a, b = polyline[:-1], polyline[1:]
    ab = b - a
    # Projection of every point on every segment, clamped to the segment: (M, K-1).
    t = np.einsum("mkd,kd->mk", points[:, None, :] - a[None], ab) / np.einsum("kd,kd->k", ab, ab)
    closest = a[None] + np.clip(t, 0.0, 1.0)[..., None] * ab[None]
    return np.linalg.norm(points[:, None, :] - closest, axis=2).min(axis=1)


@dataclass(frozen=True)
class GeometricPath:
    """A path through `waypoints` (K, d): K >= 1 distinct consecutive points, straight or splined.

    Build it with `make_path`. `knots` are the points the spline interpolates (the waypoints, plus the
    densified ones in spline mode); `s` is their cumulative chord length.
    """

    waypoints: np.ndarray
    mode: PathMode = "linear"
    knots: np.ndarray | None = None

    def __post_init__(self) -> None:
        if self.mode not in PATH_MODES:
            raise InfeasibleMotion(f"unknown path mode {self.mode!r}; expected one of {PATH_MODES}")
        wp = dedupe_waypoints(self.waypoints)
        knots = wp if self.knots is None else dedupe_waypoints(self.knots)
        for name, arr in (("waypoints", wp), ("knots", knots)):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def dof(self) -> int:
        """Dimension d of the path (3 for a Cartesian gripper position)."""
        return int(self.waypoints.shape[1])

    @property
    def is_stationary(self) -> bool:
        """True for a single point: nothing to move."""
        return len(self.waypoints) == 1

    @property
    def s(self) -> np.ndarray:
        """Cumulative chord length at each knot (K,), starting at 0."""
        assert self.knots is not None  # __post_init__ sets it
        seg = np.linalg.norm(np.diff(self.knots, axis=0), axis=1)
        return np.concatenate([[0.0], np.cumsum(seg)])

    @property
    def length(self) -> float:
        """Polyline length through the waypoints."""
        return float(np.linalg.norm(np.diff(self.waypoints, axis=0), axis=1).sum())

    def pieces(self) -> list[toppra.SplineInterpolator]:
        """The toppra paths to time one after the other, each from rest to rest.

        Linear mode: one straight two-point interpolator per segment (a two-point cubic spline with
        not-a-knot ends is the straight line, with constant unit speed in s). Spline mode: one
        interpolator through all knots. A stationary path has no pieces.
        """
        if self.is_stationary:
            return []
        if self.mode == "linear":
            return [
                toppra.SplineInterpolator([0.0, float(np.linalg.norm(b - a))], np.stack([a, b]))
                for a, b in zip(self.waypoints[:-1], self.waypoints[1:], strict=True)
            ]
        return [toppra.SplineInterpolator(self.s, self.knots)]

    def sample(self, points_per_metre: float = 2000.0) -> np.ndarray:
        """Dense points along the path (for plots and deviation checks), including both ends."""
        if self.is_stationary:
            return self.waypoints.copy()
        out = []
        for piece in self.pieces():
            s0, s1 = piece.path_interval
            n = max(2, int(np.ceil((s1 - s0) * points_per_metre)) + 1)
            out.append(piece(np.linspace(s0, s1, n)))
        return np.concatenate(out)

    def max_deviation(self, points_per_metre: float = 2000.0) -> float:
        """Largest distance from the path to the straight polyline through the waypoints (0 when linear)."""
        return float(_point_to_polyline(self.sample(points_per_metre), self.waypoints).max())


def make_path(waypoints: ArrayLike, mode: PathMode = "linear", densify: float | None = None) -> GeometricPath:
    """A geometric path through `waypoints` (K, d), consecutive duplicates dropped.

    `densify` (spline mode only): largest spacing, in path units, between the points the spline passes
    through; inserting points along the straight segments keeps the spline near the polyline. 0.02 m
    keeps typical primitive paths within a few millimetres (docs/motion.md).
    """
    wp = dedupe_waypoints(waypoints)
    if densify is not None:
        if mode != "spline":
            raise InfeasibleMotion("densify applies to spline paths only; linear paths are exact")
        if not densify > 0:
            raise InfeasibleMotion(f"densify spacing must be positive, got {densify!r}")
        return GeometricPath(wp, mode, _densify(wp, densify))
    return GeometricPath(wp, mode)
