"""Fitting a garment's flat layout to where its keypoints lie now: a rotation and a shift in the plane.

A flat layout is in the garment's frame (x right, y down, metres, as clasp_cli/planning/layout.py); the
world's y runs up the image, so the layout's y is flipped before a rotation is fitted (Kabsch). The fit
may also mirror: a garment laid out by lifting an edge and laying it back lands face down, which from
above is the mirror image of its canonical layout; the better of the two fits is kept.
No scale: the layout already has the garment's estimated size, and a fold must not shrink it to fit.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np


def fit_layout(
    flat: dict[str, np.ndarray], points: dict[str, np.ndarray], names: list[str]
) -> tuple[Callable[[np.ndarray], np.ndarray], float]:
    """A map layout point -> world (x, y) fitted over `names`, and its RMS residual there (m)."""
    src = np.array([[float(flat[n][0]), -float(flat[n][1])] for n in names])
    dst = np.array([np.asarray(points[n], float)[:2] for n in names])
    cs, cd = src.mean(axis=0), dst.mean(axis=0)
    u, _, vt = np.linalg.svd((src - cs).T @ (dst - cd))
    d = np.sign(np.linalg.det(vt.T @ u.T)) or 1.0
    best = None
    for sign in (d, -d):  # the best proper rotation, then the best mirroring
        rotation = vt.T @ np.diag([1.0, sign]) @ u.T
        shift = cd - rotation @ cs
        residual = float(np.sqrt(np.mean(np.sum((src @ rotation.T + shift - dst) ** 2, axis=1))))
        if best is None or residual < best[2]:
            best = (rotation, shift, residual)
    rotation, shift, residual = best

    def fitted(p: np.ndarray) -> np.ndarray:
        return rotation @ np.array([float(p[0]), -float(p[1])]) + shift

    return fitted, residual


def misplacements(
    flat: dict[str, np.ndarray], points: dict[str, np.ndarray], names: list[str], max_residual: float = 0.04
) -> dict[str, float]:
    """For each of `names`: how far it lies from where the layout, fitted to the others, puts it (m).

    Only where that fit is trustworthy (RMS residual on the others at most `max_residual`, m)."""
    out: dict[str, float] = {}
    for name in names:
        others = [n for n in names if n != name]
        if len(others) < 3:
            continue
        fitted, residual = fit_layout(flat, points, others)
        if residual <= max_residual:
            out[name] = float(np.linalg.norm(fitted(flat[name]) - np.asarray(points[name], float)[:2]))
    return out
