"""The executor's backend when there is no simulator: a robot that goes exactly where it is told.

`clasp execute` plays primitive phases on it to get the timed trajectory a real robot should follow:
gripper motions are recorded by the Executor (TOPP-RA timing, gripper events), grasps are taken to hold
(the next camera frame shows whether they did), and the grippers end each motion where it ends. It has
no cloth, so it never reads particles: the closed loop decides from camera frames alone.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np

from clasp_cli.dsl.arms import ARMS, HOME


@dataclass(frozen=True)
class RobotStatus:
    ok: bool = True
    reason: str = ""
    nodes: tuple[int, ...] = ()


@dataclass
class RecordingRobot:
    """ExecutionBackend's motion half (clasp_cli/sim/protocol.py), kinematic and exact."""

    dt: float
    camera: object  # the virtual top-down camera observations are made in (robot/reproject.py)
    garment: object  # SimpleNamespace(category=...): what the observers read of the garment
    floor_z: float = 0.0
    positions: dict[str, np.ndarray] = field(
        default_factory=lambda: {arm: np.array(p, dtype=float) for arm, p in HOME.items()}
    )
    held: set[str] = field(default_factory=set)
    status: RobotStatus = field(default_factory=RobotStatus)

    @classmethod
    def for_garment(cls, category: str, dt: float, camera, home=None, floor_z: float = 0.0):
        robot = cls(dt, camera, SimpleNamespace(category=category), floor_z)
        if home is not None:
            robot.positions = {arm: np.array(home[arm], dtype=float) for arm in ARMS}
        return robot

    @property
    def rest_height(self) -> float:
        return 0.0

    @property
    def box_floor_z(self) -> float:
        return self.floor_z

    def follow(self, samples: dict[str, np.ndarray]) -> RobotStatus:
        for arm, s in samples.items():
            if len(s):
                self.positions[arm] = np.array(s[-1], dtype=float)
        return self.status

    def grasp(self, arm: str, point, radius: float = 0.02, stack_radius: float = 0.0) -> RobotStatus:
        self.held.add(arm)
        return RobotStatus(True, "", (0,))  # the robot's own grasp check (if any) is its driver's job

    def release(self, arm: str) -> list[int]:
        self.held.discard(arm)
        return []

    def settle(self, seconds: float | None = None, **kwargs) -> float:
        return 0.0

    def step(self, n: int = 1) -> RobotStatus:
        return self.status

    def set_gripper_positions(self, positions: dict[str, np.ndarray]) -> RobotStatus:
        self.positions.update({arm: np.array(p, dtype=float) for arm, p in positions.items()})
        return self.status

    def gripper_positions(self) -> dict[str, np.ndarray]:
        return {arm: p.copy() for arm, p in self.positions.items()}

    def gripper_state(self) -> dict[str, SimpleNamespace]:
        return {
            arm: SimpleNamespace(position=p.copy(), nodes=(0,) if arm in self.held else ())
            for arm, p in self.positions.items()
        }

    def node_positions(self) -> np.ndarray:
        raise RuntimeError("a real robot has no cloth particles: success is judged by looking")

    def keypoints_3d(self) -> dict[str, np.ndarray]:
        raise RuntimeError("a real robot has no oracle keypoints: use the detector")

    def keypoint_names(self) -> dict[str, str]:
        raise RuntimeError("a real robot has no oracle keypoints: use the detector")

    def observe(self) -> np.ndarray:
        raise RuntimeError("RecordingRobot does not see: frames come from the camera (robot/frames.py)")

    def close(self) -> None:
        pass
