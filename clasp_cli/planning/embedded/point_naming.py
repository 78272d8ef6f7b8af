"""Naming a location in the plan language: a keypoint, or a point between two keypoints.

The planner's geometry produces locations (where an edge lands, where the crease now lies); a plan can
only say them with the usable keypoints. In order of preference: a keypoint at that location; a point on
the segment between two keypoints (the longest such segment, which is the garment's edge or a line across
it, as a person would measure "two thirds of the way from the left edge to the right edge"); the nearest
keypoint if it is close, reported as an approximation.

The other way, from a plan argument to a point in the world, is clasp_cli/primitives/locate.py.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clasp_cli.dsl.models import AcrossArg, BetweenArg, KeypointArg
from clasp_cli.planning.embedded.folding import segment_distance
from clasp_cli.planning.embedded.layout import Layout

EXACT = 0.04  # fraction of the garment size within which a keypoint *is* the location
ON_SEGMENT = 0.02  # how far off a segment a location may lie and still be "between" its ends
APPROXIMATE = 0.15  # the nearest keypoint within this fraction stands in, with a note
BEYOND = 0.25  # ... and this far for a location outside the garment (a wide hem folded onto a narrow waist)


@dataclass
class Named:
    arg: KeypointArg | BetweenArg | AcrossArg
    error: float  # distance from the wanted location, in frame units
    approximate: bool

    @property
    def label(self) -> str:
        return self.arg.label


def name_location(
    point: np.ndarray,
    layout: Layout,
    along: np.ndarray | None = None,
    allow_approximate: bool = True,
    beyond: bool = False,
) -> Named | None:
    """The plan argument for a location, or None when the usable keypoints cannot express it.

    `along` orders a between(...)'s ends: the end with the smaller projection on it comes first, so that
    a fold's target reads from the moving side ("2/3 of the way from top left to top right"). `beyond`:
    the location lies outside the garment, where no between(...) reaches; the nearest keypoint is the
    closest the plan can get.
    """
    size = layout.size()
    names = layout.usable
    best_name, best_distance = None, float("inf")
    for name in names:
        distance = float(np.linalg.norm(layout.points[name] - point))
        if distance < best_distance:
            best_name, best_distance = name, distance
    if best_name is not None and best_distance <= EXACT * size:
        return Named(KeypointArg(name=best_name), best_distance, False)
    segment = _best_segment(point, layout, along)
    if segment is not None:
        return segment
    limit = (BEYOND if beyond else APPROXIMATE) * size
    if allow_approximate and best_name is not None and best_distance <= limit:
        return Named(KeypointArg(name=best_name), best_distance, True)
    return None


def _best_segment(point: np.ndarray, layout: Layout, along: np.ndarray | None) -> Named | None:
    size = layout.size()
    names = layout.usable
    best: tuple[float, str, str, float, float] | None = None  # (length, start, end, fraction, error)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            pa, pb = layout.points[a], layout.points[b]
            length = float(np.linalg.norm(pb - pa))
            if length < 0.2 * size:
                continue
            distance, t = segment_distance(point, pa, pb)
            if distance > ON_SEGMENT * size or not 0.02 < t < 0.98:
                continue
            if best is None or length > best[0] + 1e-9:
                best = (length, a, b, t, distance)
    if best is None:
        return None
    _, start, end, t, error = best
    if along is not None:
        pa, pb = layout.points[start], layout.points[end]
        if float(np.dot(pb - pa, along)) < -1e-9:
            start, end, t = end, start, 1.0 - t
    return Named(BetweenArg(start=start, end=end, fraction=round(t, 3)), error, False)


def location(arg: KeypointArg | BetweenArg | AcrossArg, layout: Layout) -> np.ndarray:
    """Where an argument points in a layout's frame (the inverse of name_location)."""
    if isinstance(arg, KeypointArg):
        return layout.points[arg.name]
    if isinstance(arg, AcrossArg):
        from clasp_cli.primitives.locate import reflect_across

        p, a, b = (np.r_[layout.points[n], 0.0] for n in (arg.point, arg.start, arg.end))
        return reflect_across(p, a, b)[:2]
    a, b = layout.points[arg.start], layout.points[arg.end]
    return a + arg.fraction * (b - a)
