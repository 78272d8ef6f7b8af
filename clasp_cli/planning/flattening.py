"""One flattening cycle from the current observation: grasp an edge's two ends, stretch(), lay().

Used by the embedded planner whenever it is asked for the rest of a flattening task (closed loop). The
edge is chosen from what is visible now: among the garment's lay-out edges (layout.LAY_EDGES) whose two
ends are both visible, the one whose ends lie farthest apart (the least bunched, so the grasp holds a
real edge), avoiding the edge of a previous cycle that made no progress. Where no edge has both ends
visible, the two visible keypoints farthest apart; where fewer than two are visible, the two detected
ones farthest apart (hidden keypoints still have a position estimate).
"""

from __future__ import annotations

import itertools

import numpy as np

from clasp_cli.dsl.models import KeypointArg, Step
from clasp_cli.observation import Observation
from clasp_cli.planning.layout import LAY_EDGES

MIN_GAP = 0.05  # m: two points closer than this are not an edge to hold apart


def _gap(observation: Observation, a: str, b: str) -> float:
    pa, pb = observation.points[a], observation.points[b]
    return float(np.linalg.norm(np.asarray(pa, float)[:2] - np.asarray(pb, float)[:2]))


def choose_edge(
    garment: str, observation: Observation, avoid: tuple[tuple[str, str], ...] = ()
) -> tuple[tuple[str, str], str]:
    """The pair to grasp and why it was chosen."""
    visible = set(observation.visible()) & set(observation.points)
    edges = [e for e in LAY_EDGES[garment] if set(e) <= visible and _gap(observation, *e) >= MIN_GAP]
    fresh = [e for e in edges if e not in avoid and tuple(reversed(e)) not in avoid]
    pool = fresh or edges
    if pool:
        edge = max(pool, key=lambda e: _gap(observation, *e))
        return edge, "the visible edge whose ends lie farthest apart"
    for names, why in (
        (sorted(visible), "no edge has both ends visible: the two visible keypoints farthest apart"),
        (sorted(observation.points), "fewer than two keypoints visible: the two farthest apart"),
    ):
        pairs = [p for p in itertools.combinations(names, 2) if _gap(observation, *p) >= MIN_GAP]
        if pairs:
            return max(pairs, key=lambda p: _gap(observation, *p)), why
    raise ValueError("no two keypoints lie far enough apart to lay the garment out")


def flatten_cycle(
    garment: str, observation: Observation, avoid: tuple[tuple[str, str], ...] = ()
) -> tuple[list[Step], str]:
    (a, b), why = choose_edge(garment, observation, avoid)
    steps = [
        Step(primitive="grasp", args=[KeypointArg(name=a), KeypointArg(name=b)]),
        Step(primitive="stretch", args=[]),
        Step(primitive="lay", args=[]),
    ]
    return steps, why
