"""Small geometric helpers shared by the criteria (numpy only)."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

# Pairwise distance blocks stay below this many entries (about 32 MB of float64).
_BLOCK = 4_000_000


def as_points(points: ArrayLike, name: str = "points", dims: tuple[int, ...] = (2, 3)) -> np.ndarray:
    """Particle positions as a float array (N, D) with D in `dims`, N >= 1, all finite."""
    arr = np.asarray(points, dtype=float)
    if arr.ndim != 2 or arr.shape[0] == 0 or arr.shape[1] not in dims:
        raise ValueError(f"{name} must have shape (N, D) with N >= 1 and D in {dims}, got {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains NaN or infinite coordinates")
    return arr


def nearest(
    queries: np.ndarray, points: np.ndarray, exclude_self: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """Index in `points` of, and distance to, the nearest point for each query (brute force, in blocks).

    With exclude_self (queries is points) a point's own index is skipped, giving neighbour spacing.
    """
    rows = max(1, _BLOCK // max(1, len(points)))
    sq_points = (points**2).sum(axis=1)
    idx = np.empty(len(queries), dtype=np.int64)
    dist = np.empty(len(queries))
    for start in range(0, len(queries), rows):
        q = queries[start : start + rows]
        # |q - p|^2 = |q|^2 + |p|^2 - 2 q.p: one matrix product instead of an (n, N, D) difference array.
        d2 = (q**2).sum(axis=1)[:, None] + sq_points[None, :] - 2.0 * q @ points.T
        if exclude_self:
            d2[np.arange(len(q)), np.arange(start, start + len(q))] = np.inf
        best = np.argmin(d2, axis=1)
        idx[start : start + rows] = best
        # Recompute the winners' distances directly: the expanded form loses precision near zero.
        dist[start : start + rows] = np.linalg.norm(q - points[best], axis=1)
    return idx, dist


def median_spacing(points: np.ndarray) -> float:
    """Median distance from each point to its nearest neighbour (the mesh's node spacing)."""
    if len(points) < 2:
        raise ValueError("need at least two particles to measure their spacing")
    _, d = nearest(points, points, exclude_self=True)
    return float(np.median(d))


def rotation_2d(angle: float) -> np.ndarray:
    """Counter-clockwise rotation by `angle` radians about z, as a 2x2 matrix."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])
