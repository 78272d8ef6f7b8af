"""grasp_extremes: both arms close on the two ends of the garment's silhouette (its mask's diameter).

For a pile whose keypoints are hidden or bunched, where no pair of keypoints spans an edge to lay out:
the silhouette's two farthest-apart points are a pair that a lay-out can spread (the common heuristic
for grasping crumpled cloth from a mask). The diameter of a point set is attained by two of its extreme
points along some direction, so the ends are searched among the extremes along many directions: exact
to within the directions' spacing, and cheap for a mask of thousands of pixels.
"""

from __future__ import annotations

import numpy as np

from clasp_cli.dsl.models import Step
from clasp_cli.dsl.primitive_spec import unnamed_contact_label
from clasp_cli.primitives.base import ExpandContext, Phase, PrimitiveError
from clasp_cli.primitives.grasp import grasp_phases

DIRECTIONS = 90  # extreme points along this many directions over half a turn (2 degrees apart)


def silhouette_ends(surface: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The two points of `surface` (N, 3) whose (x, y) lie farthest apart."""
    xy = np.asarray(surface, dtype=float)[:, :2]
    angles = np.linspace(0.0, np.pi, DIRECTIONS, endpoint=False)
    along = xy @ np.stack([np.cos(angles), np.sin(angles)])  # (N, DIRECTIONS)
    candidates = np.unique(np.concatenate([along.argmax(axis=0), along.argmin(axis=0)]))
    pts = xy[candidates]
    gaps = np.linalg.norm(pts[:, None, :] - pts[None, :, :], axis=2)
    i, j = np.unravel_index(int(np.argmax(gaps)), gaps.shape)
    return surface[candidates[i]], surface[candidates[j]]


def contact_points(surface: np.ndarray, inset: float, min_gap: float) -> list[np.ndarray]:
    """Where the arms close: each end moved `inset` toward the other, at the surface's height there."""
    a, b = silhouette_ends(surface)
    gap = float(np.linalg.norm((b - a)[:2]))
    if gap < min_gap:
        raise PrimitiveError(
            f"the garment's silhouette is {gap * 100:.1f} cm across, under the {min_gap * 100:.0f} cm "
            "between two points to hold apart"
        )
    unit = (b - a)[:2] / gap
    xy = np.asarray(surface, dtype=float)[:, :2]
    points = []
    for end, toward in ((a, unit), (b, -unit)):
        spot = end[:2] + min(inset, gap / 4) * toward
        nearest = int(np.argmin(np.linalg.norm(xy - spot, axis=1)))  # the surface's height at the spot
        points.append(np.array([spot[0], spot[1], float(surface[nearest, 2])]))
    return points


def expand(step: Step, ctx: ExpandContext) -> list[Phase]:
    surface = ctx.grounding.surface
    if surface is None or len(surface) < 2:
        raise PrimitiveError(
            "grasp_extremes needs the garment's silhouette from the camera, and this grounding has none"
        )
    points = contact_points(np.asarray(surface, dtype=float), ctx.param("inset"), ctx.param("min_gap"))
    labels = [unnamed_contact_label(step.primitive, k) for k in (1, 2)]
    return grasp_phases(ctx, labels, points)
