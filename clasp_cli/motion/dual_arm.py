"""Several arms moving in one primitive step, on one clock, plus the gripper events between moves.

Arms that hold one cloth edge together must move together: if one arrived early the cloth between
the grippers would stretch or tear out of a grasp. So every arm's trajectory is time-scaled (slowed
uniformly, which keeps its limits) to the slowest arm's duration, rather than padded with a wait.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike

from clasp_cli.motion.limits import MotionLimits
from clasp_cli.motion.path import PathMode, make_path
from clasp_cli.motion.timing import time_parameterize
from clasp_cli.motion.trajectory import Trajectory, steps_for

GripperAction = Literal["close", "open"]
GRIPPER_ACTIONS: tuple[str, ...] = ("close", "open")


@dataclass(frozen=True)
class GripperEvent:
    """Gripper `arm` closes or opens at `time` (s from the plan's start), at `point` (world frame, m)."""

    time: float
    arm: str
    action: GripperAction
    point: tuple[float, ...]

    def __post_init__(self) -> None:
        if self.action not in GRIPPER_ACTIONS:
            raise ValueError(f"gripper action must be one of {GRIPPER_ACTIONS}, got {self.action!r}")
        if not (np.isfinite(self.time) and self.time >= 0):
            raise ValueError(f"gripper event time must be a non-negative number, got {self.time!r}")
        object.__setattr__(self, "time", float(self.time))
        object.__setattr__(self, "point", tuple(float(x) for x in self.point))

    def shifted(self, seconds: float) -> GripperEvent:
        """The same event `seconds` later."""
        return GripperEvent(self.time + seconds, self.arm, self.action, self.point)


def synchronise_trajectories(trajs: Mapping[str, Trajectory], dt: float) -> dict[str, Trajectory]:
    """Every arm's trajectory sampled every dt on one common grid, all ending together.

    The common duration is the slowest arm's, rounded up to whole steps; each arm is time-scaled to
    it (Trajectory.retime), so a faster arm moves proportionally slower and an arm with no motion holds.
    """
    if not trajs:
        raise ValueError("synchronise needs at least one arm")
    steps = steps_for(max(t.duration for t in trajs.values()), dt)
    return {arm: t.retime(steps * dt).sample(dt) for arm, t in trajs.items()}


def synchronise(trajs: Mapping[str, Trajectory], dt: float) -> dict[str, np.ndarray]:
    """Positions (T, d) per arm every dt seconds, ending together; see synchronise_trajectories."""
    return {arm: t.positions for arm, t in synchronise_trajectories(trajs, dt).items()}


@dataclass(frozen=True)
class ArmPlan:
    """What the executor plays: every arm sampled every `dt` seconds on a shared clock, and gripper events.

    `trajectories[arm].positions[k]` is where that gripper is at time k * dt. An event at time t belongs
    to step round(t / dt) (see `event_steps`).
    """

    dt: float
    trajectories: Mapping[str, Trajectory]
    events: tuple[GripperEvent, ...] = field(default=())

    def __post_init__(self) -> None:
        if not self.dt > 0:
            raise ValueError(f"dt must be positive, got {self.dt!r}")
        if not self.trajectories:
            raise ValueError("an ArmPlan needs at least one arm")
        trajs = dict(self.trajectories)
        n = {len(t.times) for t in trajs.values()}
        if len(n) != 1:
            raise ValueError(f"all arms must share one clock; sample counts differ: {sorted(n)}")
        grid = np.arange(n.pop()) * self.dt
        for arm, t in trajs.items():
            if not np.allclose(t.times, grid, rtol=0.0, atol=1e-9):
                raise ValueError(f"arm {arm!r} is not sampled every dt = {self.dt} s from 0")
        events = tuple(sorted(self.events, key=lambda e: e.time))
        duration = float(grid[-1])
        for e in events:
            if e.arm not in trajs:
                raise ValueError(f"gripper event for unknown arm {e.arm!r}; arms: {sorted(trajs)}")
            if e.time > duration + 1e-9:
                raise ValueError(f"gripper event at {e.time} s is after the plan's end ({duration} s)")
        object.__setattr__(self, "trajectories", trajs)
        object.__setattr__(self, "events", events)

    @property
    def arms(self) -> tuple[str, ...]:
        """Arm names, in insertion order."""
        return tuple(self.trajectories)

    @property
    def times(self) -> np.ndarray:
        """Sample times (T,), k * dt."""
        return next(iter(self.trajectories.values())).times

    @property
    def duration(self) -> float:
        """Seconds from the first sample to the last."""
        return float(self.times[-1])

    def positions(self, arm: str) -> np.ndarray:
        """Gripper positions (T, d) of `arm`."""
        return self.trajectories[arm].positions

    def event_steps(self) -> list[tuple[int, GripperEvent]]:
        """Each event with the index of the sample it happens at."""
        return [(int(round(e.time / self.dt)), e) for e in self.events]

    def with_gripper(self, arm: str, action: GripperAction, time: float | None = None) -> ArmPlan:
        """This plan plus `arm` closing or opening at `time` (default: the end), where the arm is then."""
        t = self.duration if time is None else float(time)
        point, _, _ = self.trajectories[arm].evaluate([t])
        event = GripperEvent(t, arm, action, tuple(point[0]))
        return ArmPlan(self.dt, self.trajectories, (*self.events, event))

    @classmethod
    def concat(cls, plans: Sequence[ArmPlan]) -> ArmPlan:
        """Plans played one after the other; each must have the same arms and dt, and continue the last."""
        if not plans:
            raise ValueError("concat needs at least one plan")
        first = plans[0]
        for i, p in enumerate(plans[1:], start=1):
            if set(p.arms) != set(first.arms):
                raise ValueError(f"plan {i} moves arms {sorted(p.arms)}, plan 0 moves {sorted(first.arms)}")
            if abs(p.dt - first.dt) > 1e-12:
                raise ValueError(f"plan {i} has dt = {p.dt}, plan 0 has dt = {first.dt}")
        trajs = {arm: Trajectory.concat([p.trajectories[arm] for p in plans]) for arm in first.arms}
        events: list[GripperEvent] = []
        offset = 0.0
        for p in plans:
            events.extend(e.shifted(offset) for e in p.events)
            offset += p.duration
        return cls(first.dt, trajs, tuple(events))


def plan_step(
    waypoints: Mapping[str, ArrayLike],
    dt: float,
    limits: MotionLimits | None = None,
    mode: PathMode = "linear",
    events: Iterable[GripperEvent] = (),
) -> ArmPlan:
    """One primitive step: waypoints (K, d) per arm -> timed, synchronised samples every dt.

    Pass every arm the executor drives; one that stays put gets its current position as its only
    waypoint and holds it. Event times are relative to this step's start.
    """
    trajs = {arm: time_parameterize(make_path(wp, mode), limits) for arm, wp in waypoints.items()}
    return ArmPlan(dt, synchronise_trajectories(trajs, dt), tuple(events))
