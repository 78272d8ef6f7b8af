"""ExecutionBackend: what the executor, the closed loop and the evaluation use of a scene.

ClothScene implements it over either physics engine (clasp_cli/sim/backends.py), and so does the tests'
kinematic stand-in (tests/loop_scene.py); a real robot's driver would implement the motion half
(follow, grasp, release, gripper read-out) and observe through its camera. Positions are metres in the
world frame (z up, table top at z = 0), one gripper sample per time step `dt`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, Protocol, runtime_checkable

import numpy as np


class Outcome(Protocol):
    """Whether an action went (or the world is) as it should, and if not, why (SimStatus, GraspResult,
    MoveResult, RobotStatus)."""

    @property
    def ok(self) -> bool: ...

    @property
    def reason(self) -> str: ...


class HeldState(Protocol):
    """One gripper: where it is and which cloth nodes it holds (empty: nothing)."""

    @property
    def position(self) -> np.ndarray: ...

    @property
    def nodes(self) -> Sequence[int]: ...


@runtime_checkable
class ExecutionBackend(Protocol):
    """Checked statically: tests/backend_types.py has mypy assign ClothScene, the tests' kinematic towel
    and clasp execute's RecordingRobot to it (tests/test_types.py runs mypy)."""

    dt: float  # seconds per time step: follow() plays one sample per step
    camera: Any  # clasp_cli.sim.camera.Camera (or a real camera with the same projection methods)
    garment: Any  # clasp_cli.garments.mesh.GarmentMesh: the cloth's mesh and keypoint binding

    @property
    def status(self) -> Outcome:
        """Whether the world is still trustworthy, and if not, why."""

    @property
    def rest_height(self) -> float:
        """Height of a cloth lying flat on the table."""

    @property
    def box_floor_z(self) -> float:
        """Height of the surface a garment rests on inside the box (0.0 without a box)."""

    def follow(self, samples: dict[str, np.ndarray]) -> Outcome:
        """Play (T, 3) gripper positions per arm, one per time step; returns the status."""

    def grasp(self, arm: str, point: Any, radius: float = 0.02, stack_radius: float = 0.0) -> Outcome:
        """Close the arm at `point`; whether it holds cloth. `stack_radius` > 0: hold every
        layer of a stack under the point within that horizontal distance (a backend may ignore it)."""

    def release(self, arm: str) -> list[int]:
        """Open the arm; returns what it let go."""

    def settle(
        self, seconds: float | None = None, *, max_seconds: float = 3.0, calm_hold: float = 0.0
    ) -> float:
        """Let the cloth come to rest (calm for `calm_hold` s, at most `max_seconds`), or wait `seconds`;
        returns the seconds spent."""

    def step(self, n: int = 1) -> Outcome:
        """Advance n time steps with the grippers still."""

    def set_gripper_positions(self, positions: dict[str, np.ndarray]) -> Outcome:
        """Move grippers at once (no time passes)."""

    def gripper_positions(self) -> dict[str, np.ndarray]: ...

    def gripper_state(self) -> Mapping[str, HeldState]:
        """Per arm: where it is and what it holds."""

    def node_positions(self) -> np.ndarray:
        """(N, 3) cloth node positions: the success criteria's input (simulators only)."""

    def keypoints_3d(self) -> dict[str, np.ndarray]:
        """Each descriptor's 3-D position (the oracle keypoint source)."""

    def keypoint_names(self) -> dict[str, str]:
        """Mesh-bound descriptor -> the name keypoints_3d gives it now (a towel's corners are named by
        where they lie: clasp_cli/garments/naming.py); the identity for every other garment."""

    def observe(self) -> np.ndarray:
        """A depth image (H, W), metres, from `camera`."""

    def close(self) -> None: ...
