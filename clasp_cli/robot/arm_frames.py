"""The two arms as they would stand in each frame of a simulated episode (`clasp run --arms`).

The simulator moves bare grippers. To show the arms, the episode's recorded motion is solved in joint
space exactly as `clasp execute` solves a cycle for a real robot (robot/joint_space.py: IK at the knots,
TOPP-RA in joint space, reach and collisions checked), so the picture is the motion a robot would be
sent, and an episode the arms could not play says so instead of being drawn. Each GIF frame was taken
at a time on the recorded clock (Executor.clock); the joint plan keeps its own pace between rests, so
a frame is matched to the joint sample that has travelled the same share of the move's path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clasp_cli.robot.joint_space import JointPlan, RobotMotionError
from clasp_cli.robot.transforms import apply, invert

NEAREST_DEPTH_M = 0.05  # a link point nearer the camera than this (or behind it) is not drawn
LINK_WIDTH_M = 0.04  # links drawn this wide (a Panda's are ~0.12 m: narrower leaves the cloth in view)


@dataclass(frozen=True)
class ArmPose:
    """One arm in one frame, in the task (simulator) frame: its link chain and its two fingers."""

    chain: np.ndarray  # (K, 3): base, joints, hand, tool point
    fingers: np.ndarray  # (F, 2, 3): each finger from its link origin to its tip


@dataclass(frozen=True)
class ArmFrames:
    """The arms in every frame of an episode, and the joint plan they come from."""

    poses: list[dict[str, ArmPose]]  # one per frame
    joint_plan: JointPlan
    frame_id: str = "base_link"  # the robot's base frame, the joint trajectory's frame
    robot: str = "panda"  # the arm model(s) the joint names belong to

    def joint_document(self):
        """The joint plan as robot/formats.py's JointTrajectory document (joints.json)."""
        from clasp_cli.robot.formats import joint_document

        return joint_document(self.joint_plan, self.frame_id, self.robot)

    def pixels(self, camera) -> list[dict[str, ArmPixels]]:
        """Per frame and arm: the arm as `camera` (sim/camera.py) sees it."""

        def project(points: np.ndarray) -> np.ndarray:
            flat = points.reshape(-1, 3)
            uv = camera.project(flat)
            uv[camera.depth_of(flat) < NEAREST_DEPTH_M] = np.nan
            return uv.reshape(*points.shape[:-1], 2)

        def seen(pose: ArmPose) -> ArmPixels:
            depth = np.maximum(camera.depth_of(pose.chain), NEAREST_DEPTH_M)
            width = camera.fx * LINK_WIDTH_M / depth
            return ArmPixels(project(pose.chain), width, depth, project(pose.fingers))

        return [{arm: seen(pose) for arm, pose in frame.items()} for frame in self.poses]


@dataclass(frozen=True)
class ArmPixels:
    """One arm in a picture: the chain's points (K, 2) in pixels (NaN: too near the camera to draw),
    its width (K,) in pixels and depth (K,) in metres at each point, the fingers (F, 2, 2)."""

    chain: np.ndarray
    width: np.ndarray
    depth: np.ndarray
    fingers: np.ndarray


def solve_arm_frames(
    chunks: list, labels: list[str], frame_times: list[float], workspace, kinematics=None
) -> ArmFrames:
    """The arms in each frame: `chunks` (the Executor's record: ArmPlans in the task frame, one per
    primitive phase, `labels` naming the plan step of each), `frame_times` on their clock. Raises
    RobotMotionError where the arms cannot play the motion (with the step) or it does not join up."""
    from clasp_cli.motion import ArmPlan, MotionLimits
    from clasp_cli.robot.joint_space import to_joint_space

    if not chunks:
        raise RobotMotionError("nothing was played: no motion to solve for the arms")
    try:
        whole = ArmPlan.concat(chunks)
    except ValueError as exc:  # a backend moved the grippers without a motion: a gap in the record
        raise RobotMotionError(
            f"the recorded motion does not join up ({exc}): a robot could not follow it"
        ) from None
    base_from_table = workspace.base_from_table()
    own = kinematics is None
    kinematics = kinematics or workspace.dual_arm()
    try:
        plan = to_joint_space(chunks, labels, kinematics, base_from_table, MotionLimits.uniform())
        table_from_base = invert(base_from_table)
        poses = []
        for t in joint_times(plan, whole, base_from_table, frame_times):
            frame = {}
            for arm, trajectory in plan.trajectories.items():
                q, _, _ = trajectory.evaluate([t])
                chain, fingers = kinematics.link_points(arm, q[0])
                tips = apply(table_from_base, fingers.reshape(-1, 3)).reshape(fingers.shape)
                frame[arm] = ArmPose(apply(table_from_base, chain), tips)
            poses.append(frame)
    finally:
        if own:
            kinematics.close()
    return ArmFrames(poses, plan, workspace.frame, workspace.robot_name())


def joint_times(plan: JointPlan, whole, base_from_table: np.ndarray, times: list[float]) -> np.ndarray:
    """The joint plan's time for each time on the Cartesian plan `whole`'s clock: in the same
    rest-to-rest move, where the joint path's tools (both together) come nearest to where the grippers
    are then. The search keeps near the same share of the path travelled (a path that comes back near
    itself is not confused), but the share alone is not enough: the spline through the 1 cm knots is a
    few per cent longer than the straight moves, which over half a metre is centimetres."""
    if not plan.breaks or plan.tools is None:
        return np.zeros(len(times))
    breaks = np.array(plan.breaks).reshape(-1, 2, 2)  # (moves, start/end, cartesian/joint)
    joint_clock = next(iter(plan.trajectories.values())).times
    arms = list(plan.tools)
    carts = {arm: apply(base_from_table, whole.positions(arm)) for arm in arms}
    out = []
    for t in times:
        move = int(np.clip(np.searchsorted(breaks[:, 0, 0], t, side="right") - 1, 0, len(breaks) - 1))
        (c0, j0), (c1, j1) = breaks[move]
        if t >= c1:  # after the last move (or between two moves: no time passes between them)
            out.append(min(j1, float(joint_clock[-1])))
            continue
        k0, k, k1 = (int(round(x / whole.dt)) for x in (c0, t, c1))
        share = _share(
            np.hstack([carts[a][k0 : k1 + 1] for a in arms]), k - k0, (t - c0) / max(c1 - c0, 1e-12)
        )
        m0, m1 = (int(np.clip(np.searchsorted(joint_clock, x - 1e-9), 0, len(joint_clock) - 1))
                  for x in (j0, j1))  # fmt: skip
        tools = np.hstack([plan.tools[a][m0 : m1 + 1] for a in arms])
        travelled = _arc(tools)
        if travelled[-1] <= 1e-9:  # a hold: the two clocks run alike
            out.append(j0 + share * (j1 - j0))
            continue
        here = np.concatenate(
            [apply(base_from_table, whole.trajectories[a].evaluate([t])[0][0]) for a in arms]
        )
        out.append(_nearest_time(tools, travelled / travelled[-1], joint_clock[m0 : m1 + 1], here, share))
    return np.array(out)


SHARE_WINDOW = 0.15  # the nearest point is looked for within this share of the path either side


def _nearest_time(tools: np.ndarray, shares: np.ndarray, clock: np.ndarray, here: np.ndarray, share: float):
    """The time at which the polyline `tools` (rows at `clock`, path shares `shares`) passes nearest to
    `here`, among the rows within SHARE_WINDOW of `share`, refined onto the segments beside that row."""
    window = np.flatnonzero(np.abs(shares - share) <= SHARE_WINDOW)
    if not len(window):
        window = np.array([int(np.argmin(np.abs(shares - share)))])
    best = int(window[np.argmin(np.linalg.norm(tools[window] - here, axis=1))])
    when, gap = float(clock[best]), float(np.linalg.norm(tools[best] - here))
    for a, b in ((best - 1, best), (best, best + 1)):
        if a < 0 or b >= len(tools):
            continue
        seg = tools[b] - tools[a]
        f = float(np.clip(np.dot(here - tools[a], seg) / max(float(np.dot(seg, seg)), 1e-18), 0.0, 1.0))
        d = float(np.linalg.norm(tools[a] + f * seg - here))
        if d < gap:
            when, gap = float(clock[a] + f * (clock[b] - clock[a])), d
    return when


def _arc(points: np.ndarray) -> np.ndarray:
    """Cumulative path length along rows of `points` (starting at 0)."""
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])


def _share(points: np.ndarray, at: int, time_share: float) -> float:
    """The share of the path through `points` travelled by row `at` (a hold: the share of the time)."""
    travelled = _arc(points)
    if travelled[-1] <= 1e-9:
        return float(np.clip(time_share, 0.0, 1.0))
    return float(travelled[min(max(at, 0), len(travelled) - 1)] / travelled[-1])
