"""Checked by mypy, not run by pytest (tests/test_types.py): every execution backend there is can stand
where the executor, the closed loop and the episode take an ExecutionBackend (clasp_cli/sim/protocol.py).
A method whose signature drifts from the protocol is a type error here, reported with the member."""

from __future__ import annotations

from loop_scene import KinematicTowel

from clasp_cli.robot.recorder import RecordingRobot
from clasp_cli.sim.protocol import ExecutionBackend
from clasp_cli.sim.scene import ClothScene


def cloth_scene(scene: ClothScene) -> ExecutionBackend:
    return scene


def kinematic_towel(scene: KinematicTowel) -> ExecutionBackend:
    return scene


def recording_robot(robot: RecordingRobot) -> ExecutionBackend:
    return robot
