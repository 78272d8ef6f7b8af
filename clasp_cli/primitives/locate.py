"""Locating: from the plan's symbolic arguments (keypoint names, between, across, receptacles) to 3-D points
in the world frame (the other way, a point to a plan argument, is planning/embedded/point_naming.py)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clasp_cli.dsl.models import AcrossArg, BetweenArg, KeypointArg, ReceptacleArg
from clasp_cli.dsl.scene import SceneSpec
from clasp_cli.primitives.errors import PrimitiveError


def reflect_across(point: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """`point` mirrored across the line through a and b, in the table plane; its height is kept. A line
    of two coincident points leaves it where it is."""
    out = np.array(point, dtype=float)
    line = (b - a)[:2]
    length = float(np.linalg.norm(line))
    if length < 1e-9:
        return out
    u = line / length
    rel = out[:2] - a[:2]
    out[:2] = a[:2] + 2.0 * float(np.dot(rel, u)) * u - rel
    return out


@dataclass
class Grounding:
    """Keypoint positions (metres, world frame) from detection or ground truth, plus the scene."""

    points: dict[str, np.ndarray]
    scene: SceneSpec
    # The garment's estimated flat layout (descriptor -> x, y in metres, any frame): what stretch and lay
    # read for the held edge's flat length (clasp_cli/loop/flat_estimate.py). None: not estimated.
    flat: dict[str, np.ndarray] | None = None
    # Descriptors seen (not covered) in the observation the points come from; None: trust every point.
    trusted: set[str] | None = None
    # Where places derived from keypoints (`between(...)`, `across(...)`) are computed from, when not from
    # `points`: the keypoints as the plan saw them (clasp_cli/loop/plan_frame.py). A fold since may have
    # moved one of those keypoints, and the same formula over today's names another place on the garment.
    planned_points: dict[str, np.ndarray] | None = None
    # The garment's surface as the camera sees it, (N, 3) world points of its mask (Observation.mask_points):
    # what a primitive that picks points from the garment's shape reads (grasp_extremes). None: not given.
    surface: np.ndarray | None = None

    def point(self, arg) -> np.ndarray:
        if isinstance(arg, KeypointArg):
            return self._named(arg.name)
        if isinstance(arg, BetweenArg):
            source = self.planned_points if self.planned_points is not None else self.points
            a, b = self._named(arg.start, source), self._named(arg.end, source)
            return a + (b - a) * arg.fraction
        if isinstance(arg, AcrossArg):
            source = self.planned_points if self.planned_points is not None else self.points
            p = self._named(arg.point, source)
            a, b = self._named(arg.start, source), self._named(arg.end, source)
            return reflect_across(p, a, b)
        if isinstance(arg, ReceptacleArg):
            return self.receptacle_centre(arg.name)
        raise TypeError(f"cannot ground {arg!r} to a point")

    def _named(self, name: str, source: dict[str, np.ndarray] | None = None) -> np.ndarray:
        source = self.points if source is None else source
        if name not in source:
            raise PrimitiveError(f'keypoint "{name}" is not available (not detected)')
        return np.asarray(source[name], dtype=float)

    def receptacle_centre(self, name: str) -> np.ndarray:
        if name == "hanger" and self.scene.hanger is not None:
            return np.array(self.scene.hanger.position, dtype=float)
        if name == "box" and self.scene.box is not None:
            x, y = self.scene.box.position
            return np.array([x, y, 0.0])

        raise PrimitiveError(f"the scene has no {name}")

    def extent_from(self, origin: np.ndarray) -> float:
        """The largest horizontal distance from `origin` to any keypoint: how far the garment hangs
        below a gripper that lifts it at `origin`."""
        pts = np.array(list(self.points.values()), dtype=float)
        return float(np.max(np.linalg.norm(pts[:, :2] - origin[None, :2], axis=1))) if len(pts) else 0.0
