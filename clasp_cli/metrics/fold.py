"""Folding: the target configuration made from fold lines, and the error of a garment against it.

Fold lines live on the table (2-D, world frame). Folding reflects the moving side's particles across
the line in the table plane and lays them, upside down, on top of the rest; folds apply in order.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from clasp_cli.metrics._geometry import as_points, median_spacing, nearest
from clasp_cli.metrics.result import MetricResult

DEFAULT_THICKNESS = 0.005  # m per cloth layer: simulated layers rest about two collision margins apart
FOLD_THRESHOLD = 0.05  # fold error (fraction of the garment's size) below which a fold succeeds

# Particles closer to the fold line than this (m) are on the line: they form the crease and stay.
_ON_LINE = 1e-9


@dataclass(frozen=True)
class FoldLine:
    """A fold along the line through table points p and q; the side containing `moving_side` is lifted."""

    p: tuple[float, float]
    q: tuple[float, float]
    moving_side: tuple[float, float]

    def __post_init__(self) -> None:
        for name in ("p", "q", "moving_side"):
            v = tuple(float(x) for x in getattr(self, name))
            if len(v) != 2 or not all(np.isfinite(v)):
                raise ValueError(f"FoldLine.{name} must be a finite 2-D point, got {getattr(self, name)!r}")
            object.__setattr__(self, name, v)
        if np.hypot(self.q[0] - self.p[0], self.q[1] - self.p[1]) == 0:
            raise ValueError("FoldLine needs two distinct points p and q")
        if abs(self._signed(np.array([self.moving_side]))[0]) <= _ON_LINE:
            raise ValueError("FoldLine.moving_side lies on the line: it picks no side")

    def _signed(self, xy: np.ndarray) -> np.ndarray:
        """Signed distance of each point to the line (positive left of p -> q)."""
        p, d = np.asarray(self.p), np.asarray(self.q) - np.asarray(self.p)
        d = d / np.linalg.norm(d)
        return d[0] * (xy[:, 1] - p[1]) - d[1] * (xy[:, 0] - p[0])

    def moving(self, xy: np.ndarray) -> np.ndarray:
        """Mask of the points (N, 2) on the moving side (points on the line stay)."""
        side = np.sign(self._signed(np.array([self.moving_side]))[0])
        return self._signed(xy) * side > _ON_LINE

    def reflect(self, xy: np.ndarray) -> np.ndarray:
        """Mirror images of the points (N, 2) across the line."""
        p, d = np.asarray(self.p), np.asarray(self.q) - np.asarray(self.p)
        d = d / np.linalg.norm(d)
        rel = xy - p
        along = rel @ d
        return p + 2 * along[:, None] * d - rel


def fold_target(
    flat_points: ArrayLike, folds: Sequence[FoldLine], thickness: float = DEFAULT_THICKNESS
) -> np.ndarray:
    """Where each particle (N, 3) of the flat garment ends up after the folds, applied in order.

    For each fold, with top_s the highest stationary particle and top_m the highest moving one:
    moving particles get (x, y) reflected across the line and z' = top_s + thickness + (top_m - z),
    i.e. the moving part turns over (its top layer lands on the stack, its bottom layer ends on top).
    If nothing stays put the whole garment turns over in place (top_s = lowest z - thickness).
    """
    pts = as_points(flat_points, "flat_points", dims=(3,)).copy()
    if not thickness >= 0:
        raise ValueError(f"thickness must be non-negative, got {thickness!r}")
    for fold in folds:
        move = fold.moving(pts[:, :2])
        if not move.any():
            continue
        stay = ~move
        top_s = pts[stay, 2].max() if stay.any() else pts[:, 2].min() - thickness
        top_m = pts[move, 2].max()
        pts[move, :2] = fold.reflect(pts[move, :2])
        pts[move, 2] = top_s + thickness + (top_m - pts[move, 2])
    return pts


def garment_size(flat_points: ArrayLike) -> float:
    """The normaliser for fold errors: the diagonal of the flat garment's (x, y) bounding box, m."""
    xy = as_points(flat_points, "flat_points")[:, :2]
    return float(np.linalg.norm(xy.max(axis=0) - xy.min(axis=0)))


def _align_xy(points: np.ndarray, target: np.ndarray, reflect: bool) -> np.ndarray:
    """`points` moved rigidly in the table plane (rotation about z + translation) onto `target`.

    2-D Kabsch: the least-squares rotation angle is atan2(sum of cross products, sum of dot products)
    of the centred (x, y). With `reflect`, x is mirrored first (an improper alignment), for mirror
    symmetries. z is left alone: layers must match as they are.
    """
    src = points[:, :2] * (np.array([-1.0, 1.0]) if reflect else 1.0)
    a = src - src.mean(axis=0)
    b = target[:, :2] - target[:, :2].mean(axis=0)
    angle = np.arctan2(np.sum(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]), np.sum(a * b))
    c, s = np.cos(angle), np.sin(angle)
    out = points.copy()
    out[:, :2] = a @ np.array([[c, s], [-s, c]]) + target[:, :2].mean(axis=0)
    return out


def _mean_distance(points: np.ndarray, target: np.ndarray) -> float:
    return float(np.linalg.norm(points - target, axis=1).mean())


def fold_error(points: ArrayLike, target: ArrayLike, size: float, align: bool = True) -> float:
    """Mean particle distance to the target, over `size`: (1/N) sum_i ||T(x_i) - t_i|| / size.

    T is the best rigid motion of the table plane (rotation about z + translation of x, y; least
    squares, no scaling); z is compared as is. Particle i of `points` corresponds to particle i of
    `target`. align=False compares in place (when the fold's position on the table matters).
    """
    pts = as_points(points, dims=(3,))
    tgt = as_points(target, "target", dims=(3,))
    if pts.shape != tgt.shape:
        raise ValueError(f"points {pts.shape} and target {tgt.shape} must match particle for particle")
    if not size > 0:
        raise ValueError(f"size must be positive, got {size!r}")
    moved = _align_xy(pts, tgt, reflect=False) if align else pts
    return _mean_distance(moved, tgt) / size


def fold_error_symmetric(
    points: ArrayLike,
    target: ArrayLike,
    size: float,
    symmetries: Sequence[ArrayLike],
    align: bool = True,
) -> float:
    """fold_error minimised over the garment's symmetries: min over perm of error against target[perm].

    Each permutation maps particle i to its symmetric counterpart perm[i] (mirror_permutation makes
    one). Folding a symmetric garment the mirrored way yields target[perm] mirrored in the table
    plane, so with a permutation the alignment may also mirror (x, y); whether a permutation is a
    mirror or a rotation is not known here, so both are tried. The identity (no permutation) is
    always included and aligned without mirroring: a mirrored garment with its own particle labels
    would be one turned inside out.
    """
    pts = as_points(points, dims=(3,))
    tgt = as_points(target, "target", dims=(3,))
    best = fold_error(pts, tgt, size, align)
    for k, perm in enumerate(symmetries):
        perm = np.asarray(perm)
        if perm.shape != (len(tgt),) or not np.array_equal(np.sort(perm), np.arange(len(tgt))):
            raise ValueError(f"symmetries[{k}] is not a permutation of {len(tgt)} particle indices")
        permuted = tgt[perm]
        best = min(best, fold_error(pts, permuted, size, align))
        if align:
            best = min(best, _mean_distance(_align_xy(pts, permuted, reflect=True), permuted) / size)
    return best


def mirror_permutation(flat_points: ArrayLike, axis: int, tol: float | None = None) -> np.ndarray:
    """For a mirror-symmetric flat mesh, the index of each particle's mirror image.

    axis 0 mirrors x about the centre of the (x, y) bounding box (a left-right mirror), axis 1
    mirrors y. Each particle's image is its nearest particle to the mirrored position. Raises
    ValueError when the mesh is not symmetric: an image farther than `tol` (default: a quarter of the
    median neighbour spacing) or two particles claiming one image.
    """
    pts = as_points(flat_points, "flat_points")
    if axis not in (0, 1):
        raise ValueError(f"axis must be 0 (mirror x) or 1 (mirror y), got {axis!r}")
    xy = pts[:, :2]
    centre = 0.5 * (xy[:, axis].min() + xy[:, axis].max())
    mirrored = xy.copy()
    mirrored[:, axis] = 2 * centre - mirrored[:, axis]
    perm, dist = nearest(mirrored, xy)
    if tol is None:
        tol = 0.25 * median_spacing(xy) if len(xy) > 1 else np.inf
    if dist.max() > tol:
        raise ValueError(
            f"mesh is not mirror-symmetric about axis {axis}: an image is {dist.max():.3g} m off"
        )
    if len(np.unique(perm)) != len(perm):
        raise ValueError(f"mirror images about axis {axis} are not one-to-one")
    return perm


@dataclass(frozen=True, kw_only=True)
class FoldResult(MetricResult):
    """Folding: error = (symmetric) fold error as a fraction of the garment size."""

    error: float


def fold_success(
    points: ArrayLike,
    target: ArrayLike,
    size: float,
    threshold: float = FOLD_THRESHOLD,
    symmetries: Sequence[ArrayLike] = (),
    align: bool = True,
) -> FoldResult:
    """A fold succeeds when its error against the target is below `threshold` (fraction of size)."""
    err = fold_error_symmetric(points, target, size, symmetries, align)
    ok = err < threshold
    verdict = "folded" if ok else "not folded as asked"
    return FoldResult(
        success=bool(ok),
        reason=f"{verdict}: mean particle error {err:.1%} of the garment size (threshold {threshold:.0%})",
        error=err,
    )
