"""Trajectory documents a robot reads, in the robot's base frame (docs/robot.md; `clasp schema multidof`).

- `clasp-multidof/1`: shaped like ROS `trajectory_msgs/MultiDOFJointTrajectory`: one transform (position
  and orientation) per gripper per sample, with twists, `time_from_start` as {sec, nanosec}, and the
  gripper commands on the same clock.
- `clasp-joint-trajectory/1`: one ROS `trajectory_msgs/JointTrajectory` per arm (robot/joint_space.py).
- `clasp-waypoints/1`: MoveIt-style pose waypoints: per arm, the motion between gripper commands as a
  short list of poses (the sampled path simplified to 1 mm), what `computeCartesianPath` takes.

The pydantic models are the formats' one definition: documents are built through them and their JSON
Schemas come from them. Orientation: the grippers point straight down (tool z along -z of the table);
their yaw is the one the primitives imply (`gripper_yaws`).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from clasp_cli.motion.dual_arm import ArmPlan
from clasp_cli.robot.transforms import matrix_quaternion, rpy_matrix

MULTIDOF_FORMAT = "clasp-multidof/1"
WAYPOINTS_FORMAT = "clasp-waypoints/1"
JOINT_FORMAT = "clasp-joint-trajectory/1"
SIMPLIFY_TOLERANCE_M = 0.001  # waypoints keep the sampled path to within a millimetre
FINGER_GAP = {"open": 0.08, "close": 0.0}  # metres between the fingers (a Franka hand's range)
# A free hand turns its yaw only once the grippers are this far apart (or from the start of its travel if
# they never are): a Franka hand is about 20 cm across its fingers, so two turning closer than that meet.
TURN_CLEARANCE_M = 0.25


class _Doc(BaseModel):
    model_config = ConfigDict(extra="forbid")


class Duration(_Doc):
    """builtin_interfaces/Duration."""

    sec: int = Field(ge=0)
    nanosec: int = Field(ge=0, le=999_999_999)

    @classmethod
    def of(cls, seconds: float) -> Duration:
        total = int(round(float(seconds) * 1e9))
        return cls(sec=total // 1_000_000_000, nanosec=total % 1_000_000_000)

    def seconds(self) -> float:
        return self.sec + self.nanosec * 1e-9


class Vector3(_Doc):
    x: float
    y: float
    z: float


class Quaternion(_Doc):
    x: float
    y: float
    z: float
    w: float


class Transform(_Doc):
    """geometry_msgs/Transform: the gripper's tool frame in the header's frame."""

    translation: Vector3
    rotation: Quaternion


class Twist(_Doc):
    linear: Vector3
    angular: Vector3


class Header(_Doc):
    frame_id: str = Field(description="The frame every pose is in (the robot's base frame).")


class MultiDOFPoint(_Doc):
    """trajectory_msgs/MultiDOFJointTrajectoryPoint: one entry per joint name, in its order."""

    transforms: list[Transform]
    velocities: list[Twist]
    accelerations: list[Twist]
    time_from_start: Duration


class GripperCommand(_Doc):
    """A gripper opens or closes at this time (control_msgs/GripperCommand's position: finger gap, m)."""

    time_from_start: Duration
    joint_name: str
    command: Literal["close", "open"]
    position: float = Field(description="Finger gap to go to, metres.")


class MultiDOFTrajectory(_Doc):
    format: Literal["clasp-multidof/1"] = MULTIDOF_FORMAT
    header: Header
    joint_names: list[str] = Field(description="One name per gripper (its tool frame), e.g. left_gripper.")
    points: list[MultiDOFPoint]
    gripper_commands: list[GripperCommand] = Field(description="In time order, on the points' clock.")


class Pose(_Doc):
    """geometry_msgs/Pose."""

    position: Vector3
    orientation: Quaternion


class WaypointSegment(_Doc):
    """One arm's motion from `start` for `duration` through `waypoints` (the first is where it is),
    then its gripper command, if any."""

    arm: Literal["left", "right"]
    start: Duration
    duration: Duration
    waypoints: list[Pose]
    then: Literal["close", "open"] | None = None


class WaypointPlan(_Doc):
    format: Literal["clasp-waypoints/1"] = WAYPOINTS_FORMAT
    frame_id: str
    end_effector_links: dict[str, str]
    tolerance_m: float = Field(description="The waypoints follow the timed path to within this.")
    segments: list[WaypointSegment] = Field(description="Every arm's segments, ordered by start time.")


# ----- orientation ---------------------------------------------------------------------------------
def held_masks(plan: ArmPlan) -> dict[str, np.ndarray]:
    """(T,) bool per arm: whether it holds the cloth at each sample (closed since its last close)."""
    n = len(plan.times)
    masks = {arm: np.zeros(n, dtype=bool) for arm in plan.arms}
    for arm in plan.arms:
        closed_at = None
        for step, event in plan.event_steps():
            if event.arm != arm:
                continue
            if event.action == "close":
                closed_at = step
            elif closed_at is not None:
                masks[arm][closed_at:step] = True
                closed_at = None
        if closed_at is not None:
            masks[arm][closed_at:] = True
    return masks


def gripper_yaws(plan: ArmPlan) -> dict[str, np.ndarray]:
    """Each gripper's yaw (radians about the task frame's z) at every sample.

    While both arms hold the cloth, each gripper's fingers close across the held edge: the yaw is the
    edge's direction (left gripper to right gripper), so a `rotate` turns the wrists with the garment.
    A gripper holding alone keeps the yaw it grasped with; a free one turns from its last yaw to the
    yaw of its next grasp (_fill_free: once the grippers are apart, by half way). The gripper is
    symmetric under a half turn, so the edge's direction is taken modulo pi, nearest to the last yaw (no
    flips). Zero before anything.
    """
    held = held_masks(plan)
    n = len(plan.times)
    both = np.ones(n, dtype=bool)
    for arm in ("left", "right"):
        both &= held.get(arm, np.zeros(n, dtype=bool))
    edge = np.zeros(n)
    clear = np.ones(n, dtype=bool)  # the grippers far enough apart for a hand to turn
    if {"left", "right"} <= set(plan.arms):
        d = plan.positions("right")[:, :2] - plan.positions("left")[:, :2]  # left gripper to right
        if both.any():
            edge = np.arctan2(d[:, 1], d[:, 0])
        clear = np.linalg.norm(d, axis=1) >= TURN_CLEARANCE_M
    out = {}
    for arm in plan.arms:
        yaw = np.full(n, np.nan)
        last = 0.0
        for k in range(n):
            if both[k]:
                last = last + _wrap_half(edge[k] - last)
                yaw[k] = last
            elif held[arm][k]:
                yaw[k] = last
        out[arm] = _fill_free(yaw, clear)
    return out


def _wrap_half(angle: float) -> float:
    """`angle` moved by a multiple of pi into [-pi/2, pi/2)."""
    return (angle + math.pi / 2) % math.pi - math.pi / 2


def _fill_free(yaw: np.ndarray, clear: np.ndarray | None = None) -> np.ndarray:
    """NaN runs (free travel) turned from the yaw before them to the yaw after them, then held, so the
    hand arrives at its grasp already turned (two hands closing on points close together are narrow along
    the line between them only once turned); leading/trailing runs held. The turn starts at the run's
    first sample where `clear` (the grippers TURN_CLEARANCE_M apart) holds, or at its start where it never
    does, and ends half way from there to the grasp: two hands that let go of one edge 18 cm apart and
    turned at once met, each 20 cm wide across its fingers."""
    known = np.flatnonzero(np.isfinite(yaw))
    if not len(known):
        return np.zeros_like(yaw)
    index = np.arange(len(yaw), dtype=float)
    out = np.interp(index, known, yaw[known])
    for k0, k1 in zip(known[:-1], known[1:], strict=True):
        if k1 - k0 > 1:
            free = np.arange(k0 + 1, k1)
            start = k0
            if clear is not None and clear[free].any():
                start = int(free[np.argmax(clear[free])]) - 1
            share = np.clip((index[k0 + 1 : k1] - start) / ((k1 - start) / 2.0), 0.0, 1.0)
            out[k0 + 1 : k1] = yaw[k0] + (yaw[k1] - yaw[k0]) * share
    return out


def tool_rotation(yaw: float) -> np.ndarray:
    """The tool frame pointing straight down (z to -z), turned by `yaw` about the vertical."""
    return rpy_matrix(0.0, 0.0, yaw) @ rpy_matrix(math.pi, 0.0, 0.0)


# ----- the documents -------------------------------------------------------------------------------
class ToolPath:
    """The grippers' tool frames in the base frame at every sample of `plan` (a task-frame ArmPlan)."""

    def __init__(self, plan: ArmPlan, base_from_table: np.ndarray):
        self.plan, self.transform = plan, np.asarray(base_from_table, dtype=float)
        rotation = self.transform[:3, :3]
        self.yaws = gripper_yaws(plan)
        self.positions, self.velocities, self.accelerations = {}, {}, {}
        self.rotations, self.yaw_rates, self.yaw_accels = {}, {}, {}
        for arm in plan.arms:
            traj = plan.trajectories[arm]
            self.positions[arm] = traj.positions @ rotation.T + self.transform[:3, 3]
            self.velocities[arm] = traj.velocities @ rotation.T
            acc = traj.accelerations if traj.accelerations is not None else np.zeros_like(traj.positions)
            self.accelerations[arm] = acc @ rotation.T
            yaw = self.yaws[arm]
            rate = np.gradient(yaw, plan.dt) if len(yaw) > 1 else np.zeros_like(yaw)
            self.yaw_rates[arm] = rate
            self.yaw_accels[arm] = np.gradient(rate, plan.dt) if len(yaw) > 1 else np.zeros_like(yaw)
            self.rotations[arm] = np.stack([rotation @ tool_rotation(float(y)) for y in yaw])
        self.up = rotation[:, 2]  # the table's vertical in the base frame: the axis yaw turns about

    def transform_at(self, arm: str, k: int) -> Transform:
        p, q = self.positions[arm][k], matrix_quaternion(self.rotations[arm][k])
        return Transform(translation=_vec(p), rotation=Quaternion(x=q[0], y=q[1], z=q[2], w=q[3]))

    def twist_at(self, arm: str, k: int, derivative: int = 1) -> Twist:
        """Velocity (derivative 1) or acceleration (2) of the tool frame: linear, and about the vertical."""
        linear = (self.velocities if derivative == 1 else self.accelerations)[arm][k]
        angular = (self.yaw_rates if derivative == 1 else self.yaw_accels)[arm][k]
        return Twist(linear=_vec(linear), angular=_vec(self.up * angular))

    def pose_at(self, arm: str, k: int) -> Pose:
        t = self.transform_at(arm, k)
        return Pose(position=t.translation, orientation=t.rotation)


def _vec(v) -> Vector3:
    x, y, z = (float(c) + 0.0 for c in v)  # "+ 0.0": no -0.0 in files
    return Vector3(x=x, y=y, z=z)


def gripper_commands(events) -> list[GripperCommand]:
    """Gripper events (motion.GripperEvent) as commands on the trajectory's clock."""
    return [
        GripperCommand(
            time_from_start=Duration.of(e.time),
            joint_name=f"{e.arm}_gripper",
            command=e.action,
            position=FINGER_GAP[e.action],
        )  # fmt: skip
        for e in events
    ]


def gripper_joint_names(arms) -> list[str]:
    return [f"{arm}_gripper" for arm in arms]


def multidof_document(path: ToolPath, frame_id: str) -> MultiDOFTrajectory:
    plan, arms = path.plan, list(path.plan.arms)
    points = []
    for k, t in enumerate(plan.times):
        points.append(
            MultiDOFPoint(
                transforms=[path.transform_at(arm, k) for arm in arms],
                velocities=[path.twist_at(arm, k) for arm in arms],
                accelerations=[path.twist_at(arm, k, derivative=2) for arm in arms],
                time_from_start=Duration.of(t),
            )
        )
    commands = gripper_commands(plan.events)
    return MultiDOFTrajectory(
        header=Header(frame_id=frame_id), joint_names=gripper_joint_names(arms), points=points,
        gripper_commands=commands,
    )  # fmt: skip


def waypoint_document(path: ToolPath, frame_id: str, links: dict[str, str] | None = None) -> WaypointPlan:
    """Per arm, the samples between its gripper commands, simplified to `SIMPLIFY_TOLERANCE_M`."""
    plan = path.plan
    segments: list[WaypointSegment] = []
    last = len(plan.times) - 1
    for arm in plan.arms:
        cuts = [(step, e.action) for step, e in plan.event_steps() if e.arm == arm]
        start = 0
        for end, action in [*cuts, (last, None)]:
            if end < start or (end == start and action is None):
                continue
            keep = _simplify(path.positions[arm][start : end + 1], path.yaws[arm][start : end + 1])
            segments.append(
                WaypointSegment(
                    arm=arm,
                    start=Duration.of(plan.times[start]),
                    duration=Duration.of(plan.times[end] - plan.times[start]),
                    waypoints=[path.pose_at(arm, start + i) for i in keep],
                    then=action,
                )  # fmt: skip
            )
            start = end
    segments.sort(key=lambda s: (s.start.seconds(), s.arm))
    links = links or {arm: f"{arm}_gripper" for arm in plan.arms}
    return WaypointPlan(
        frame_id=frame_id, end_effector_links=links, tolerance_m=SIMPLIFY_TOLERANCE_M, segments=segments
    )


def _simplify(points: np.ndarray, yaws: np.ndarray, tol: float = SIMPLIFY_TOLERANCE_M) -> list[int]:
    """Indices of the samples to keep (Ramer-Douglas-Peucker; yaw counts 1 mm per 0.01 rad)."""
    data = np.hstack([points, (yaws * (tol / 0.01))[:, None]])
    keep = {0, len(data) - 1}
    stack = [(0, len(data) - 1)]
    while stack:
        a, b = stack.pop()
        if b - a < 2:
            continue
        seg = data[b] - data[a]
        rel = data[a + 1 : b] - data[a]
        length = float(np.linalg.norm(seg))
        if length < 1e-12:
            dist = np.linalg.norm(rel, axis=1)
        else:
            proj = np.clip(rel @ seg / length**2, 0.0, 1.0)
            dist = np.linalg.norm(rel - proj[:, None] * seg, axis=1)
        i = int(np.argmax(dist))
        if dist[i] > tol:
            keep.add(a + 1 + i)
            stack.extend([(a, a + 1 + i), (a + 1 + i, b)])
    return sorted(keep)


class JointTrajectoryPoint(_Doc):
    """trajectory_msgs/JointTrajectoryPoint."""

    positions: list[float]
    velocities: list[float]
    accelerations: list[float]
    time_from_start: Duration


class ArmJointTrajectory(_Doc):
    """trajectory_msgs/JointTrajectory for one arm (what a joint trajectory controller takes)."""

    joint_names: list[str]
    points: list[JointTrajectoryPoint]


class JointTrajectoryDocument(_Doc):
    format: Literal["clasp-joint-trajectory/1"] = JOINT_FORMAT
    header: Header
    robot: str = Field(description="The arm model (robot description) the joint names belong to.")
    arms: dict[str, ArmJointTrajectory] = Field(description="One JointTrajectory per arm, on one clock.")
    gripper_commands: list[GripperCommand]
    tracking_error_m: float = Field(description="Largest tool distance (by FK) from the Cartesian path.")
    min_clearance_m: float = Field(description="Closest the two arms' links come.")


def joint_document(plan, frame_id: str, robot: str) -> JointTrajectoryDocument:
    """`plan` (robot/joint_space.py JointPlan) as one JointTrajectory per arm."""
    arms = {}
    for arm, traj in plan.trajectories.items():
        acc = traj.accelerations if traj.accelerations is not None else np.zeros_like(traj.positions)
        points = [
            JointTrajectoryPoint(
                positions=(traj.positions[k] + 0.0).tolist(),
                velocities=(traj.velocities[k] + 0.0).tolist(),
                accelerations=(acc[k] + 0.0).tolist(),
                time_from_start=Duration.of(t),
            )  # fmt: skip
            for k, t in enumerate(traj.times)
        ]
        arms[arm] = ArmJointTrajectory(joint_names=plan.joint_names[arm], points=points)
    commands = gripper_commands(plan.events)
    return JointTrajectoryDocument(
        header=Header(frame_id=frame_id), robot=robot, arms=arms, gripper_commands=commands,
        tracking_error_m=plan.tracking_error_m, min_clearance_m=plan.min_clearance_m,
    )  # fmt: skip


SCHEMAS: dict[str, type[BaseModel]] = {
    "multidof": MultiDOFTrajectory,
    "waypoints": WaypointPlan,
    "joint-trajectory": JointTrajectoryDocument,
}
