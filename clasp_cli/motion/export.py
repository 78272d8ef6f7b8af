"""Trajectory files for a real robot (or a later replay): JSON shaped like ROS JointTrajectory.

One `trajectory_msgs/JointTrajectory`-like block per arm (joint_names + points with time_from_start,
positions, velocities, accelerations) plus the gripper events; `time_from_start` is a float in seconds
rather than ROS's {sec, nanosec}. For Cartesian plans the "joints" are the gripper's x, y, z in the
world frame. The format is described, with an example, in docs/motion.md.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from clasp_cli.io_utils import write_text_atomic
from clasp_cli.motion.dual_arm import ArmPlan, GripperEvent
from clasp_cli.motion.trajectory import Trajectory

FORMAT = "clasp-trajectory/1"
UNITS = {"time": "s", "position": "m", "velocity": "m/s", "acceleration": "m/s^2"}
CARTESIAN_JOINTS = ("x", "y", "z")


class TrajectoryFileError(ValueError):
    """A trajectory file that does not follow clasp-trajectory/1; the message says where."""


def trajectory_document(plan: ArmPlan, joint_names: Sequence[str] = CARTESIAN_JOINTS) -> dict[str, Any]:
    """The JSON-ready dict for `plan` (what export_trajectory writes)."""
    arms: dict[str, Any] = {}
    for arm, traj in plan.trajectories.items():
        if traj.dof != len(joint_names):
            raise ValueError(f"arm {arm!r} has {traj.dof} coordinates but {len(joint_names)} joint names")
        points = []
        for k, t in enumerate(traj.times):
            # "+ 0.0" turns -0.0 (from scaling a zero) into 0.0, so files read cleanly.
            point = {
                "time_from_start": float(t),
                "positions": (traj.positions[k] + 0.0).tolist(),
                "velocities": (traj.velocities[k] + 0.0).tolist(),
            }
            if traj.accelerations is not None:
                point["accelerations"] = (traj.accelerations[k] + 0.0).tolist()
            points.append(point)
        arms[arm] = {"joint_names": list(joint_names), "points": points}
    return {
        "format": FORMAT,
        "frame": "world",
        "units": dict(UNITS),
        "dt": plan.dt,
        "arms": arms,
        "gripper_events": [
            {"time": e.time, "arm": e.arm, "action": e.action, "point": list(e.point)} for e in plan.events
        ],
    }


def export_trajectory(
    plan: ArmPlan, path: str | os.PathLike[str], joint_names: Sequence[str] = CARTESIAN_JOINTS
) -> Path:
    """Write `plan` to `path` atomically (temporary file in the same folder, then os.replace).

    A reader never sees a half-written file, and an interrupted export leaves any old file intact.
    """
    target = Path(path)
    write_text_atomic(target, json.dumps(trajectory_document(plan, joint_names), indent=1))
    return target


def _require(cond: object, where: str, message: str) -> None:
    if not cond:
        raise TrajectoryFileError(f"{where}: {message}")


def _vector(value: Any, n: int, where: str) -> list[float]:
    _require(isinstance(value, list) and len(value) == n, where, f"expected a list of {n} numbers")
    for x in value:
        ok = isinstance(x, int | float) and not isinstance(x, bool) and math.isfinite(x)
        _require(ok, where, f"expected finite numbers, got {x!r}")
    return [float(x) for x in value]


def _arm(name: str, block: Any) -> Trajectory:
    where = f"arms.{name}"
    _require(isinstance(block, dict), where, "expected an object")
    names = block.get("joint_names")
    _require(
        isinstance(names, list) and names and all(isinstance(n, str) for n in names),
        where,
        "joint_names must be a non-empty list of strings",
    )
    points = block.get("points")
    _require(isinstance(points, list) and points, where, "points must be a non-empty list")
    n = len(names)
    times, pos, vel, acc = [], [], [], []
    for k, pt in enumerate(points):
        w = f"{where}.points[{k}]"
        _require(isinstance(pt, dict), w, "expected an object")
        t = pt.get("time_from_start")
        _require(
            isinstance(t, int | float) and not isinstance(t, bool) and math.isfinite(t),
            w,
            "time_from_start must be a number of seconds",
        )
        times.append(float(t))
        pos.append(_vector(pt.get("positions"), n, f"{w}.positions"))
        vel.append(_vector(pt.get("velocities"), n, f"{w}.velocities"))
        if "accelerations" in pt:
            acc.append(_vector(pt["accelerations"], n, f"{w}.accelerations"))
    _require(len(acc) in (0, len(points)), where, "accelerations must be on every point or on none")
    _require(times[0] == 0.0, where, "the first point must have time_from_start 0")
    _require(
        all(b > a for a, b in zip(times, times[1:], strict=False)),
        where,
        "time_from_start must increase strictly",
    )
    return Trajectory(np.array(times), np.array(pos), np.array(vel), np.array(acc) if acc else None)


def load_trajectory(path: str | os.PathLike[str]) -> ArmPlan:
    """Read and validate a clasp-trajectory/1 file; raises TrajectoryFileError naming the bad field."""
    try:
        doc = json.loads(Path(path).read_text(encoding="utf-8"))
    except json.JSONDecodeError as err:
        raise TrajectoryFileError(f"{path}: not JSON ({err})") from err
    _require(isinstance(doc, dict), str(path), "expected a JSON object")
    _require(doc.get("format") == FORMAT, "format", f"expected {FORMAT!r}, got {doc.get('format')!r}")
    _require(doc.get("frame") == "world", "frame", f"expected 'world', got {doc.get('frame')!r}")
    units = doc.get("units")
    required_units = {k: UNITS[k] for k in ("time", "position", "velocity")}
    _require(
        isinstance(units, dict) and all(units.get(k) == v for k, v in required_units.items()),
        "units",
        f"expected {required_units}",
    )
    dt = doc.get("dt")
    _require(
        isinstance(dt, int | float) and not isinstance(dt, bool) and dt > 0, "dt", "must be a positive number"
    )
    arms = doc.get("arms")
    _require(isinstance(arms, dict) and arms, "arms", "expected a non-empty object")
    trajs = {name: _arm(name, block) for name, block in arms.items()}
    raw_events = doc.get("gripper_events", [])
    _require(isinstance(raw_events, list), "gripper_events", "expected a list")
    events = []
    for k, e in enumerate(raw_events):
        w = f"gripper_events[{k}]"
        _require(
            isinstance(e, dict) and {"time", "arm", "action", "point"} <= set(e),
            w,
            "expected an object with time, arm, action, point",
        )
        point = e["point"]
        _require(isinstance(point, list), f"{w}.point", "expected a list of numbers")
        try:
            events.append(
                GripperEvent(e["time"], e["arm"], e["action"], tuple(_vector(point, len(point), w)))
            )
        except (TypeError, ValueError) as err:
            raise TrajectoryFileError(f"{w}: {err}") from err
    try:
        return ArmPlan(float(dt), trajs, tuple(events))
    except ValueError as err:
        raise TrajectoryFileError(f"{path}: {err}") from err
