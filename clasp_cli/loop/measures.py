"""What a cycle did, measured from observations only (the depth image, its mask, the keypoints).

- `coverage`: the garment's observed footprint over its estimated flat area (flat_estimate.py);
  `progress` is the footprint's change over the cycle, over the same (current) estimated flat area, so
  that a better size estimate is not mistaken for progress.
- `looks_flat`: with detected keypoints, whether the look's silhouette is a flat garment's
  (flat_estimate.py): the loop does not take a coverage estimate for done on a look that is not.
- `target_errors`: for each point a `moveto` carried to a keypoint target, the distance from the
  target (grounded before the cycle) to where the carried point now lies (`carried_point`). By
  position, not by name: a towel's corner names follow the image, so a folded corner is renamed.
Hanging and placing cycles carry the garment to a receptacle: their targets are not keypoints and are
not measured yet (the mask would have to tell the garment from the hanger and the box).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np

from clasp_cli.observation import Observation


@dataclass
class CycleMeasure:
    coverage: float
    progress: float
    target_errors: dict[str, float] = field(default_factory=dict)  # held label -> m
    # whether the look's silhouette shows the garment flat (flat_estimate.py); None: not judged so
    looks_flat: bool | None = None

    def worst_miss(self, tolerance: float) -> tuple[str, float] | None:
        """The held point farthest from its target, if any is beyond the tolerance."""
        misses = [(k, v) for k, v in self.target_errors.items() if v > tolerance]
        return max(misses, key=lambda kv: kv[1]) if misses else None

    def to_dict(self) -> dict:
        out = asdict(self)
        out["coverage"], out["progress"] = round(self.coverage, 4), round(self.progress, 4)
        out["target_errors"] = {k: round(v, 4) for k, v in self.target_errors.items()}
        if self.looks_flat is None:
            del out["looks_flat"]
        return out


UNMOVED = 0.01  # m: a keypoint this close to where the same name lay before the cycle did not move


def carried_point(before: Observation, after: Observation, released: np.ndarray) -> np.ndarray | None:
    """Where the point let go at `released` now lies (None when no keypoint is visible).

    The visible keypoint nearest to where the gripper opened, skipping keypoints still where the same
    name lay before the cycle (the target itself, left uncovered by a short fold, is one), unless every
    visible keypoint is such (a towel's corners are renamed by position, so a perfect fold looks so).
    """
    visible = [n for n in after.visible() if n in after.points]
    moved = [
        n
        for n in visible
        if n not in before.points
        or np.linalg.norm(np.asarray(after.points[n], float)[:2] - np.asarray(before.points[n], float)[:2])
        > UNMOVED
    ]
    names = moved or visible
    if not names:
        return None
    points = np.array([np.asarray(after.points[n], float)[:2] for n in names])
    return points[int(np.argmin(np.linalg.norm(points - np.asarray(released, float)[:2], axis=1)))]


def target_error(before: Observation, after: Observation, target, released) -> float:
    point = carried_point(before, after, released)
    return float("inf") if point is None else float(np.linalg.norm(point - np.asarray(target, float)[:2]))


def measure_cycle(
    before: Observation,
    after: Observation,
    reference_area: float,
    targets: dict[str, tuple[np.ndarray, np.ndarray]],
    looks_flat: bool | None = None,
) -> CycleMeasure:
    """`targets`: held label -> (target point, where its gripper opened)."""
    errors = {
        label: target_error(before, after, target, released) for label, (target, released) in targets.items()
    }
    area = after.covered_area()
    return CycleMeasure(
        coverage=area / reference_area,
        progress=(area - before.covered_area()) / reference_area,
        target_errors=errors,
        looks_flat=looks_flat,
    )
