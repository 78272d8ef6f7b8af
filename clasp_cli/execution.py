"""Playing primitive phases on a scene: TOPP-RA timing, gripper ops, settling, frames, the export record.

The scene is an ExecutionBackend (clasp_cli/sim/protocol.py: follow, grasp, release, settle, status, dt,
gripper positions): ClothScene on either physics engine, clasp execute's RecordingRobot, the tests'
kinematic towel; mypy checks that each of them is one (tests/backend_types.py).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from clasp_cli.motion import ArmPlan, MotionLimits, Trajectory, plan_step
from clasp_cli.primitives import ARMS_ORDER, DrapeCheck, GripperOp, Motion, Phase, Settle
from clasp_cli.sim.protocol import ExecutionBackend

# How long the cloth must stay calm (mean node speed under the scene's calm speed) before a settle phase
# ends early: a held garment's swing slows at each turn, and a single calm step there is not rest.
SETTLE_CALM_HOLD = 0.1  # s
# Before a verdict the cloth must stay calm longer: a garment sliding off a bar slowly is not at rest.
JUDGE_CALM_HOLD = 0.25  # s


def settle_for_judging(scene: ExecutionBackend, seconds: float, until_calm: bool = True) -> float:
    """Let the cloth come to rest before its criterion is judged: until calm, at most `seconds` (or
    all of `seconds`, without `until_calm`); returns the simulated seconds it took."""
    if not until_calm:
        return scene.settle(seconds)
    return scene.settle(max_seconds=seconds, calm_hold=JUDGE_CALM_HOLD)


class ExecutionFailed(RuntimeError):
    """The episode cannot go on: no cloth to grasp, an unstable simulation, an infeasible motion."""


class GraspFailed(ExecutionFailed):
    """A gripper closed on no cloth: the scene is intact, so a closed loop may look again and retry."""


class Snagged(ExecutionFailed):
    """Over the hanger bar the garment is not draped (snagged on the bar, or too little of it past the
    bar): the grippers did not let go, so a closed loop may carry it over again."""

    def __init__(self, message: str, drape: dict):
        super().__init__(message)
        self.drape = drape


@dataclass
class Executor:
    scene: ExecutionBackend
    limits: MotionLimits = field(default_factory=MotionLimits.uniform)
    frame_every: int = 0  # record a frame every N simulation steps (0: none)
    on_frame: Callable[[], None] | None = None
    skip_free_travel: bool = True  # do not simulate empty-handed travel (see motion())
    # A settle phase ends once the cloth is calm (at most the phase's time), see settle(): for an engine
    # whose Backend.calm_settles says so, never for a robot, which must wait the whole time.
    settle_until_calm: bool = False
    record: list[ArmPlan] = field(default_factory=list)  # what was played, for trajectory export
    sim_steps: int = 0
    drapes: list[dict] = field(default_factory=list)  # every drape check's reading, in order
    # where the scene is on the clock of `record` (its concatenation, s): what each frame taken by
    # `on_frame` shows is the recorded motion at this time (the arms in the GIF: robot/arm_frames.py)
    clock: float = 0.0

    def positions(self) -> dict[str, np.ndarray]:
        return {arm: np.asarray(p, dtype=float) for arm, p in self.scene.gripper_positions().items()}

    def _follow(self, samples: dict[str, np.ndarray], label: str = "") -> None:
        total = len(next(iter(samples.values())))
        chunk = self.frame_every or total
        begin = self.clock  # the recorded time of the scene before the first of these samples
        for start in range(0, total, chunk):
            self.scene.follow({arm: s[start : start + chunk] for arm, s in samples.items()})
            self.sim_steps += min(chunk, total - start)
            self.clock = begin + min(start + chunk, total) * self.scene.dt
            if self.on_frame is not None and self.frame_every:
                self.on_frame()
            self._check(label)

    def _check(self, label: str = "") -> None:
        status = self.scene.status
        if not status.ok:
            where = f" during {label}" if label else ""
            raise ExecutionFailed(f"simulation failed{where}: {status.reason}")

    def motion(self, phase: Motion) -> None:
        current = self.positions()
        waypoints = {arm: phase.waypoints.get(arm, current[arm][None, :]) for arm in ARMS_ORDER}
        for arm in phase.waypoints:  # start exactly where the gripper is, whatever the plan assumed
            waypoints[arm] = np.vstack([current[arm], phase.waypoints[arm][1:]])
        try:
            limits = self.limits if phase.speed >= 1.0 else self.limits.scaled(phase.speed)
            plan = plan_step(waypoints, self.scene.dt, limits)
        except ValueError as exc:  # InfeasibleMotion is a ValueError
            raise ExecutionFailed(f"{phase.label or 'motion'}: {exc}") from None
        self.record.append(plan)
        if len(plan.times) <= 1:
            return
        if self.skip_free_travel and not any(s.nodes for s in self.scene.gripper_state().values()):
            # Nothing is held: the grippers cannot touch the cloth (they have no collision shape), so the
            # resting cloth does not need simulating while they travel. Jump to the end; the recorded
            # trajectory keeps the full timing for export. Saves about a third of an episode's steps.
            moved = self.scene.set_gripper_positions({arm: plan.positions(arm)[-1] for arm in plan.arms})
            if not moved.ok:
                raise ExecutionFailed(f"{phase.label or 'motion'}: {moved.reason}")
            self.clock += plan.duration
            if self.on_frame is not None and self.frame_every:
                self.on_frame()
            return
        self._follow({arm: plan.positions(arm)[1:] for arm in plan.arms}, phase.label)

    def gripper(self, op: GripperOp) -> None:
        if op.action == "close":
            result = self.scene.grasp(op.arm, op.point, op.radius, op.stack_radius)
            if not result.ok:
                if self.scene.status.ok:
                    raise GraspFailed(f"grasp with the {op.arm} arm failed: {result.reason}")
                raise ExecutionFailed(f"grasp with the {op.arm} arm failed: {result.reason}")
        else:
            self.scene.release(op.arm)
        if self.record:
            self.record[-1] = self.record[-1].with_gripper(op.arm, op.action)
        self._check(f"{op.arm} gripper {op.action}")

    def settle(self, phase: Settle) -> None:
        steps = int(round(phase.seconds / self.scene.dt))
        if steps <= 0:
            return
        current = self.positions()
        hold = {
            arm: Trajectory.still(current[arm], steps * self.scene.dt).sample(self.scene.dt)
            for arm in ARMS_ORDER
        }
        self.record.append(ArmPlan(self.scene.dt, hold))
        if not self.settle_until_calm:
            still = {arm: np.repeat(current[arm][None, :], steps, axis=0) for arm in ARMS_ORDER}
            self._follow(still, "settling")
            return
        # The rest of a settle is dead time: once the cloth is calm nothing changes until the grippers
        # move again, so it is not simulated (the recorded hold keeps the whole wait for export).
        spent = self.scene.settle(max_seconds=steps * self.scene.dt, calm_hold=SETTLE_CALM_HOLD)
        self.sim_steps += int(round(spent / self.scene.dt))
        self.clock += steps * self.scene.dt
        if self.on_frame is not None and self.frame_every:
            self.on_frame()
        self._check("settling")

    def drape_check(self, check: DrapeCheck) -> None:
        """Read the drape sensor (a backend without one skips the check) and refuse to let go of a
        garment that is not draped over the bar."""
        sensor = getattr(self.scene, "drape_state", None)
        if sensor is None:
            return
        state = sensor(check.bar_centre, check.far, check.bar_radius)
        reading = state.to_dict()
        self.drapes.append(reading)
        if state.stretch > check.max_stretch:
            raise Snagged(
                f"snagged on the bar: the held edge is stretched {state.stretch:.1f}x (at most "
                f"{check.max_stretch:g}x before letting go)",
                reading,
            )
        if state.past_share < check.min_past_share:
            raise Snagged(
                f"not draped: {state.past_share:.0%} of the garment is past the bar (at least "
                f"{check.min_past_share:.0%} before letting go)",
                reading,
            )

    def play(self, phases: list[Phase]) -> None:
        for phase in phases:
            if isinstance(phase, Motion):
                self.motion(phase)
            elif isinstance(phase, GripperOp):
                self.gripper(phase)
            elif isinstance(phase, DrapeCheck):
                self.drape_check(phase)
            else:
                self.settle(phase)

    def exported_plan(self) -> ArmPlan | None:
        return ArmPlan.concat(self.record) if self.record else None
