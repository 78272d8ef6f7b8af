"""What a primitive produces: phases the executor plays in order (motions, gripper ops, settling)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import numpy as np

from clasp_cli.dsl.arms import ARMS  # one definition, with HOME (dsl/arms.py)
from clasp_cli.dsl.arms import HOME as _HOME
from clasp_cli.dsl.primitive_spec import PrimitiveSpec
from clasp_cli.primitives.errors import PrimitiveError  # noqa: F401 - re-exported: primitives.base's API
from clasp_cli.primitives.locate import Grounding

ARMS_ORDER = ARMS  # the order arms are driven and exported in
# Where the arms wait, out of the camera's view (the robot stands at the image bottom, -y).
HOME = {arm: np.array(position) for arm, position in _HOME.items()}


@dataclass
class Motion:
    """Each listed arm moves through its waypoints (K, 3); arms not listed hold still. Arms end together."""

    waypoints: dict[str, np.ndarray]
    label: str = ""
    speed: float = 1.0  # fraction of the arm's velocity limits (accelerations scale with its square)


@dataclass
class GripperOp:
    arm: str
    action: Literal["close", "open"]
    point: np.ndarray  # where the gripper closes (the contact point) or opens
    radius: float = 0.0  # close: cloth nodes within this distance are held
    stack_radius: float = 0.0  # close: > 0 holds every layer under the point within this (horizontal)


@dataclass
class Settle:
    seconds: float


@dataclass
class DrapeCheck:
    """Before letting go over the hanger bar: is the garment draped, or snagged on the bar?
    (clasp_cli/sim/drape.py). `far` points across the bar toward the side the grippers went down."""

    bar_centre: np.ndarray
    far: np.ndarray
    bar_radius: float
    max_stretch: float
    min_past_share: float


Phase = Motion | GripperOp | Settle | DrapeCheck


@dataclass
class ArmState:
    """Where each gripper is and what it holds (the contact's label), as the plan unfolds."""

    positions: dict[str, np.ndarray] = field(default_factory=lambda: {a: HOME[a].copy() for a in ARMS})
    held: dict[str, str] = field(default_factory=dict)  # arm -> contact label, in grasp order
    # where the held garment was carried over the hanger bar: (bar centre, far direction, bar radius)
    over_bar: tuple[np.ndarray, np.ndarray, float] | None = None

    def free_arms(self) -> list[str]:
        return [a for a in ARMS if a not in self.held]

    def held_arms(self) -> list[str]:
        return list(self.held)


@dataclass
class ExpandContext:
    """Everything a primitive may read: its spec (parameters), the grounding, the arm state."""

    spec: PrimitiveSpec
    grounding: Grounding
    state: ArmState
    family: str | None = None  # the task's family: parameters may differ by family (by_family)

    def param(self, name: str) -> float:
        return self.spec.param(name, self.family)


def lifted(point: np.ndarray, height: float) -> np.ndarray:
    out = np.array(point, dtype=float)
    out[2] = height
    return out


def arc(start: np.ndarray, end: np.ndarray, peak: float, samples: int = 9) -> np.ndarray:
    """Waypoints along a half-ellipse from start to end rising `peak` above the straight line.

    Folding along an arc (rather than dragging straight across) keeps the held edge from sweeping
    the cloth beneath it.
    """
    theta = np.linspace(0.0, np.pi, samples)
    blend = ((1 - np.cos(theta)) / 2)[:, None]
    points = start[None, :] * (1 - blend) + end[None, :] * blend
    points[:, 2] += peak * np.sin(theta)
    return points
