"""Where a plan's targets are now: what re-observation re-grounds and what it keeps.

A plan is written against one observation (the plan-time one). Before each later cycle the episode looks
again, and the two kinds of argument are treated differently (docs/loop.md, "Re-grounding"):

- **contact points** (what `grasp` picks up) named by a keypoint are grounded on the current observation:
  the gripper must close where that cloth is now. A contact `between(a, b, f)` is a place on the garment
  as planned; once a fold has moved `a` onto `b`, the same formula over today's keypoints collapses onto
  `b` (a T-shirt's hem middle after its left half is folded over), so it is located like a target;
- **targets** (where `moveto` carries it) keep their plan-time meaning: "between the shoulders at 0.642"
  is the place the planner meant on the garment as it lay then, not the same formula over keypoints that
  an earlier fold has moved. If the garment as a whole moved (slid, turned), the targets move with it:
  the rigid motion is fitted to the keypoints that kept their shape, which a fold's unmoved half does.

Targets keep their plan-time height too. Taking it from the current depth image instead (the top of the
stack a second fold lands on) sent a node through the table in 3 of 8 fold-towel-twice trials on
PyBullet (bench seeds 0-7; with the plan-time height 7 of 8 folded, as before the change).
"""

from __future__ import annotations

from itertools import combinations

import numpy as np

# A keypoint that moved less than this (m) after the rigid motion is removed moved with the garment
INLIER_TOLERANCE = 0.02
MIN_INLIERS = 3


def _rigid_2d(src: np.ndarray, dst: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares rotation and shift (no reflection, no scale) taking src (K, 2) onto dst."""
    cs, cd = src.mean(axis=0), dst.mean(axis=0)
    h = (src - cs).T @ (dst - cd)
    u, _, vt = np.linalg.svd(h)
    d = np.sign(np.linalg.det(vt.T @ u.T)) or 1.0
    rotation = vt.T @ np.diag([1.0, d]) @ u.T
    return rotation, cd - rotation @ cs


def garment_motion(
    before: dict[str, np.ndarray],
    after: dict[str, np.ndarray],
    tolerance: float = INLIER_TOLERANCE,
    carried: frozenset[str] | set[str] = frozenset(),
) -> tuple[np.ndarray, np.ndarray]:
    """The garment's rigid motion on the table (2x2 rotation, 2-vector shift) from `before` to `after`
    keypoints (name -> world point), fitted to the keypoints that moved together; identity when too few
    agree. A fold moves part of the keypoints: they are outliers, and among equally good fits the one
    closest to no motion wins (a fold's moved half can look like a motion of its own).

    `carried`: keypoints the plan's own grasps have moved since `before`; they are left out of the fit
    (while at least MIN_INLIERS others remain). Two folds at right angles are two reflections, which
    together are a rotation by a half turn: the towel's corner folded twice has turned rigidly, and its
    four keypoints outvoted the three of the unmoved quarter (one 2.3 cm off) after a fold that dragged
    it; the third fold was then carried to the far side of the table (issue 12)."""
    names = [n for n in before if n in after]
    if len([n for n in names if n not in carried]) >= MIN_INLIERS:
        names = [n for n in names if n not in carried]
    identity = (np.eye(2), np.zeros(2))
    if len(names) < MIN_INLIERS:
        return identity
    src = np.array([before[n][:2] for n in names], dtype=float)
    dst = np.array([after[n][:2] for n in names], dtype=float)

    def inliers(rotation: np.ndarray, shift: np.ndarray) -> np.ndarray:
        return np.linalg.norm(src @ rotation.T + shift - dst, axis=1) < tolerance

    def size(motion: tuple[np.ndarray, np.ndarray]) -> float:  # metres moved, plus radians turned
        rotation, shift = motion
        return float(np.linalg.norm(shift)) + abs(float(np.arctan2(rotation[1, 0], rotation[0, 0])))

    best, best_count = identity, int(inliers(*identity).sum())
    for i, j in combinations(range(len(names)), 2):
        if abs(np.linalg.norm(src[i] - src[j]) - np.linalg.norm(dst[i] - dst[j])) > tolerance:
            continue  # no rigid motion takes this pair onto itself
        candidate = _rigid_2d(src[[i, j]], dst[[i, j]])
        count = int(inliers(*candidate).sum())
        if count > best_count or (count == best_count and size(candidate) < size(best)):
            best, best_count = candidate, count
    if best_count < MIN_INLIERS:
        return identity
    keep = inliers(*best)
    return _rigid_2d(src[keep], dst[keep])


def targets_now(
    plan_observation, observation, carried: frozenset[str] | set[str] = frozenset()
) -> dict[str, np.ndarray]:
    """The plan-time keypoint positions moved by the garment's rigid motion since (heights as they were):
    what `moveto` targets are grounded on. `carried`: the keypoints the plan has grasped since."""
    rotation, shift = garment_motion(plan_observation.points, observation.points, carried=carried)
    out: dict[str, np.ndarray] = {}
    for name, point in plan_observation.points.items():
        xy = rotation @ np.asarray(point[:2], dtype=float) + shift
        out[name] = np.array([xy[0], xy[1], float(point[2])])
    return out
