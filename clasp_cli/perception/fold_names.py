"""A towel's names carried through its folds: where each named point went, predicted from the robot's moves.

A towel is named by the image (garments/naming.py): spread out, its corners take the names of their image
directions. Folded, its corners lie stacked and keep the names they had before the fold, which the image
no longer shows: the network, trained on image-direction names (perception/dataset/labels.py), names the
folded towel's rectangle as if it were a towel, so after "fold left to right" its "bottom middle" is the
middle of the folded towel's bottom edge where the fold's own names put it at the fold's end. The robot
knows what it did, though. A fold cycle grasps points and lets them go elsewhere; a towel is a sheet, so
the fold's crease is the line halfway between where the grasps took hold and where they let go
(perpendicular to the way they moved), and every point on the grasped side of it is laid over, mirrored
across it. So, from the last look the names were sure of (a spread towel, named by its rectangle:
silhouette_names.py), each fold moves the named points by that mirror, and the next look's names are the
predicted points, each moved onto the network's nearest point (of any name) within SNAP_M: the network
finds the folded towel's corners and edge middles well, only not their names.

Only towels: the other garments' names belong to their pattern, not the image, and the network gives a
folded T-shirt's sleeve its own name (their folds move limbs, which a mirror of everything past a crease
would not describe). The chain starts again at every look of the towel spread out, and ends at any cycle
that is not a fold (a flattening stretch, a receptacle): their moves are not mirrors.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

SNAP_M = 0.04  # a predicted point takes the network's nearest point within this (m, on the table)
# Scores of carried names (P(right) as the planner and the loop read them): not measured per keypoint
# yet; the snapped ones are as sure as the network's place, the predicted-only ones a fold's guess.
SNAPPED_SCORE = 0.9
PREDICTED_SCORE = 0.6

Move = tuple[np.ndarray, np.ndarray]  # (where a grasp took hold, where its gripper let go), world (m)


def fold_across(points: dict[str, np.ndarray], moves: Sequence[Move]) -> dict[str, np.ndarray]:
    """`points` (name -> world point) after a fold whose grasps moved as `moves`: the crease halfway
    along the moves, every point on the grasped side of it mirrored across it (in the table plane; the
    height is the next look's). No moves, or moves that go nowhere: the points as they were."""
    if not moves:
        return {n: np.asarray(p, float).copy() for n, p in points.items()}
    start = np.array([np.asarray(g, float)[:2] for g, _ in moves])
    end = np.array([np.asarray(t, float)[:2] for _, t in moves])
    way = (end - start).mean(axis=0)
    length = float(np.linalg.norm(way))
    if length < 1e-6:
        return {n: np.asarray(p, float).copy() for n, p in points.items()}
    normal = way / length  # from the grasped side across the crease
    crease = ((start + end) / 2).mean(axis=0)
    out = {}
    for name, point in points.items():
        p = np.asarray(point, float).copy()
        side = float(np.dot(p[:2] - crease, normal))
        if side < 0:
            p[:2] -= 2 * side * normal
        out[name] = p
    return out


def snap_to_seen(
    predicted: dict[str, np.ndarray], seen: dict[str, np.ndarray]
) -> tuple[dict[str, np.ndarray], set[str]]:
    """Each predicted point moved onto the nearest of the look's `seen` points (any name) within SNAP_M
    (table plane); returns the points and the names that snapped."""
    candidates = [np.asarray(p, float) for p in seen.values()]
    out, snapped = {}, set()
    for name, point in predicted.items():
        if candidates:
            distances = [float(np.linalg.norm(c[:2] - point[:2])) for c in candidates]
            nearest = int(np.argmin(distances))
            if distances[nearest] <= SNAP_M:
                out[name] = candidates[nearest].copy()
                snapped.add(name)
                continue
        out[name] = np.asarray(point, float).copy()
    return out, snapped
