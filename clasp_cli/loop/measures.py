"""What a cycle did, measured from observations only (the depth image, its mask, the keypoints).

- `coverage`: the garment's observed footprint over its estimated flat area (flat_estimate.py);
  `progress` is its change over the cycle.
- `target_errors`: for each point a `moveto` carried to a keypoint target, the distance from the
  target (grounded before the cycle) to the nearest visible keypoint after it. The nearest *any*
  keypoint, not the one of the same name: a towel's corner names follow the image, so a folded corner
  is renamed by where it now lies.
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

    def worst_miss(self, tolerance: float) -> tuple[str, float] | None:
        """The held point farthest from its target, if any is beyond the tolerance."""
        misses = [(k, v) for k, v in self.target_errors.items() if v > tolerance]
        return max(misses, key=lambda kv: kv[1]) if misses else None

    def to_dict(self) -> dict:
        out = asdict(self)
        out["coverage"], out["progress"] = round(self.coverage, 4), round(self.progress, 4)
        out["target_errors"] = {k: round(v, 4) for k, v in self.target_errors.items()}
        return out


def target_error(observation: Observation, target: np.ndarray) -> float:
    seen = [
        np.asarray(observation.points[n], float)[:2] for n in observation.visible() if n in observation.points
    ]
    if not seen:
        return float("inf")
    return float(np.min(np.linalg.norm(np.array(seen) - np.asarray(target, float)[:2], axis=1)))


def measure_cycle(
    before: float,
    after: Observation,
    coverage: float,
    targets: dict[str, np.ndarray],
) -> CycleMeasure:
    errors = {label: target_error(after, point) for label, point in targets.items()}
    return CycleMeasure(
        coverage=coverage,
        progress=coverage - before,
        target_errors=errors,
    )
