"""Names carried through folds: where each named point went, predicted from the robot's moves.

After a fold a garment's keypoints lie stacked, the ones underneath hidden, and a towel's keep the names
they had before the fold, which the image no longer shows (garments/naming.py: spread out, a towel's
corners take the names of their image directions). The network, trained on single frames, names a folded
towel's rectangle as if it were a towel (perception/dataset/labels.py): after "fold left to right" its
"bottom middle" is the middle of the folded towel's bottom edge, where the fold's own names put it at the
fold's end; and it guesses where a folded T-shirt's hidden hem lies. The robot knows what it did, though.
A fold cycle grasps points and carries them to targets; cloth folds like a sheet, so the crease is the
line halfway between where the grasps took hold and where they were carried (across the way they moved),
and every point on the grasped side of it is laid over, mirrored across it. So, from the last look whose
names were sure (a garment lying flat, named by its fitted outline: silhouette_names.py), each fold moves
the named points by that mirror, and the next look names each point:
- by the network's own point of that name, where it lies within AGREE_M of the prediction (the network
  saw it, and places it finer);
- else by the network's nearest point of any name within SNAP_M (it finds a folded towel's corners and
  edge middles well, only not their names);
- else where the fold put it (a point under the fold, which nothing shows).

A sleeve folded onto the body is not a sheet folded whole: its crease is the shoulder seam, not halfway
along the move, and a mirror of everything past the halfway line laid a tucked sleeve's shoulder and
armpit onto the body (a T-shirt's storage fold). So where every grasp holds a point of one limb (the
card's `limbs`, the outline's turning parts: silhouette.py), only the grasped points move, each to where
it was carried.

The chain ends at any cycle that is not a fold (a flattening stretch, a receptacle: their moves are no
mirrors). A look of the garment lying flat again starts it afresh where the outline's names agree with
the chain's (most points within AGREE_M of their predictions); where they do not, the outline was fitted
end for end (a T-shirt with both sleeves tucked is nearly a rectangle) and the chain goes on.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

AGREE_M = 0.06  # the network's point of the same name this near the prediction is taken (m, on the table)
SNAP_M = 0.04  # else a predicted point takes the network's nearest point of any name within this
# Scores of carried names: P(within 8 px, 3.2 cm, of the truth), measured on the looks after the folds of
# the seven multi-step fold tasks, rotated starts, MuJoCo, 10 trials each (`clasp bench --audit-coverage`,
# 922b568; docs/bench/rotated-multistep-audit-model-mujoco-922b568.jsonl): taken from the look 70.5% of
# 947, predicted only 69.5% of 433. (The loop reads scores on flattening only, where no names are carried.)
SNAPPED_SCORE = 0.71
PREDICTED_SCORE = 0.70

# (the grasped label: a keypoint's name or a place's, where the grasp took hold, where it was carried to)
Move = tuple[str, np.ndarray, np.ndarray]


def fold_across(
    points: dict[str, np.ndarray], moves: Sequence[Move], limbs: dict[str, int] | None = None
) -> dict[str, np.ndarray]:
    """`points` (name -> world point) after a fold whose grasps moved as `moves`: the crease halfway
    along the moves, every point on the grasped side of it mirrored across it (in the table plane; the
    height is the next look's). `limbs` (keypoint name -> its limb, silhouette.py's `on_limb`): where
    every grasp holds a point of one limb, only the grasped points move, to where they were carried. No
    moves, or moves that go nowhere: the points as they were."""
    out = {n: np.asarray(p, float).copy() for n, p in points.items()}
    if not moves:
        return out
    held_limbs = {(limbs or {}).get(label) for label, _, _ in moves}
    if len(held_limbs) == 1 and None not in held_limbs:  # a sleeve tucked: the body stays
        for label, _, carried_to in moves:
            if label in out:
                out[label][:2] = np.asarray(carried_to, float)[:2]
        return out
    start = np.array([np.asarray(g, float)[:2] for _, g, _ in moves])
    end = np.array([np.asarray(t, float)[:2] for _, _, t in moves])
    way = (end - start).mean(axis=0)
    length = float(np.linalg.norm(way))
    if length < 1e-6:
        return out
    normal = way / length  # from the grasped side across the crease
    crease = ((start + end) / 2).mean(axis=0)
    for p in out.values():
        side = float(np.dot(p[:2] - crease, normal))
        if side < 0:
            p[:2] -= 2 * side * normal
    return out


def snap_to_seen(
    predicted: dict[str, np.ndarray], seen: dict[str, np.ndarray]
) -> tuple[dict[str, np.ndarray], set[str]]:
    """Each predicted point named from the look's `seen` points (name -> world point): its own name's
    within AGREE_M, else the nearest of any name within SNAP_M, else the prediction (table plane; see
    the module's docstring). Returns the points and the names taken from the look."""
    candidates = [np.asarray(p, float) for p in seen.values()]
    out, snapped = {}, set()
    for name, point in predicted.items():
        own = seen.get(name)
        if own is not None and float(np.linalg.norm(np.asarray(own, float)[:2] - point[:2])) <= AGREE_M:
            out[name] = np.asarray(own, float).copy()
            snapped.add(name)
            continue
        if candidates:
            distances = [float(np.linalg.norm(c[:2] - point[:2])) for c in candidates]
            nearest = int(np.argmin(distances))
            if distances[nearest] <= SNAP_M:
                out[name] = candidates[nearest].copy()
                snapped.add(name)
                continue
        out[name] = np.asarray(point, float).copy()
    return out, snapped


def agrees_with(predicted: dict[str, np.ndarray], seen: dict[str, np.ndarray]) -> bool:
    """Whether most of the names in both lie within AGREE_M of each other (table plane)."""
    common = [n for n in predicted if n in seen]
    near = sum(
        float(np.linalg.norm(np.asarray(predicted[n], float)[:2] - np.asarray(seen[n], float)[:2])) <= AGREE_M
        for n in common
    )
    return bool(common) and 2 * near > len(common)
