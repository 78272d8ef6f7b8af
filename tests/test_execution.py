"""The executor on a kinematic stand-in scene: timing, gripper ops, failures, the export record."""

from __future__ import annotations

from dataclasses import dataclass, field
from types import SimpleNamespace

import numpy as np
import pytest
from scenes import TOWEL

from clasp_cli.dsl.plan_text import parse_plan_text
from clasp_cli.dsl.primitive_spec import default_primitives
from clasp_cli.dsl.scene import SceneSpec
from clasp_cli.execution import SETTLE_CALM_HOLD, ExecutionFailed, Executor
from clasp_cli.primitives import HOME, ArmState, ExpandContext, Grounding, expand_step


@dataclass
class Status:
    ok: bool = True
    reason: str = ""


@dataclass
class KinematicScene:
    """Grippers go exactly where they are told; grasps succeed unless told otherwise."""

    dt: float = 1 / 120
    grasp_ok: bool = True
    status: Status = field(default_factory=Status)
    pos: dict = field(default_factory=lambda: {a: p.copy() for a, p in HOME.items()})
    trace: list = field(default_factory=list)
    events: list = field(default_factory=list)

    held: set = field(default_factory=set)
    calm_after: float = 0.1  # s into a settle the cloth is at rest
    settles: list = field(default_factory=list)

    def gripper_positions(self):
        return {a: p.copy() for a, p in self.pos.items()}

    def gripper_state(self):
        return {
            a: SimpleNamespace(position=p.copy(), nodes=(1, 2) if a in self.held else ())
            for a, p in self.pos.items()
        }

    def set_gripper_positions(self, positions):
        self.pos.update({a: np.array(p) for a, p in positions.items()})
        self.trace.append({a: p.copy() for a, p in self.pos.items()})
        return Status()

    def follow(self, samples):
        for k in range(len(next(iter(samples.values())))):
            for arm, s in samples.items():
                self.pos[arm] = np.array(s[k])
            self.trace.append({a: p.copy() for a, p in self.pos.items()})

    def grasp(self, arm, point, radius, stack_radius=0.0):
        self.events.append(("close", arm, np.array(point)))
        if self.grasp_ok:
            self.held.add(arm)
        return Status(self.grasp_ok, "" if self.grasp_ok else "no cloth within 2.5 cm")

    def release(self, arm):
        self.events.append(("open", arm, self.pos[arm].copy()))
        self.held.discard(arm)

    def settle(self, seconds=None, *, max_seconds=3.0, calm_hold=0.0):
        """A cloth that comes to rest `calm_after` seconds into any settle."""
        spent = min(max_seconds, self.calm_after + calm_hold) if seconds is None else seconds
        self.settles.append((max_seconds, calm_hold, spent))
        return spent


def play(
    text: str, scene: KinematicScene, skip_free_travel: bool = False, settle_until_calm: bool = False
) -> Executor:
    plan = parse_plan_text(text)
    grounding = Grounding({k: np.array(v) for k, v in TOWEL.items()}, SceneSpec())
    state = ArmState(positions=scene.gripper_positions())
    executor = Executor(scene, skip_free_travel=skip_free_travel, settle_until_calm=settle_until_calm)
    library = default_primitives()
    for step in plan.steps:
        executor.play(expand_step(step, ExpandContext(library[step.primitive], grounding, state)))
    return executor


FOLD = 'garment towel\ngrasp("top left", "bottom left")\nmoveto("top right", "bottom right")\nrelease()\n'


def test_fold_closes_at_the_corners_and_opens_over_the_targets():
    scene = KinematicScene()
    executor = play(FOLD, scene)
    closes = {arm: p for action, arm, p in scene.events if action == "close"}
    opens = {arm: p for action, arm, p in scene.events if action == "open"}
    assert set(closes) == set(opens) == {"left", "right"}
    corners = {tuple(np.round(p[:2], 6)) for p in closes.values()}
    assert corners == {(-0.2, 0.2), (-0.2, -0.2)}
    targets = {tuple(np.round(p[:2], 6)) for p in opens.values()}
    assert targets == {(0.2, 0.2), (0.2, -0.2)}
    # Played at the simulation rate and within the default limits (0.5 m/s per axis).
    positions = np.array([[t["left"], t["right"]] for t in scene.trace])
    speed = np.abs(np.diff(positions, axis=0)) / scene.dt
    assert speed.max() <= 0.5 * 1.01
    plan = executor.exported_plan()
    assert plan is not None and len(plan.events) == 4
    assert plan.duration == pytest.approx(len(scene.trace) * scene.dt, abs=2 * scene.dt)


def test_failed_grasp_stops_with_a_reason():
    with pytest.raises(ExecutionFailed, match="no cloth"):
        play(FOLD, KinematicScene(grasp_ok=False))


def test_unstable_simulation_stops_with_a_reason():
    scene = KinematicScene()
    scene.status = Status(False, "NaN in node positions")
    with pytest.raises(ExecutionFailed, match="NaN"):
        play(FOLD, scene)


def test_empty_handed_travel_is_not_simulated_but_recorded():
    full, fast = KinematicScene(), KinematicScene()
    recorded = play(FOLD, full).exported_plan()
    skipped = play(FOLD, fast, skip_free_travel=True).exported_plan()
    assert len(fast.trace) < 0.8 * len(full.trace)  # fewer simulation steps
    assert skipped.duration == pytest.approx(recorded.duration)  # the export keeps real timing
    assert [e[:2] for e in fast.events] == [e[:2] for e in full.events]


def test_a_settle_ends_once_the_cloth_is_calm_and_the_export_keeps_the_whole_wait():
    waited, calm = KinematicScene(), KinematicScene()
    full = play(FOLD, waited)
    short = play(FOLD, calm, settle_until_calm=True)
    assert waited.settles == [], "without the option a settle is played step by step"
    (asked, hold, spent), *_ = calm.settles
    assert asked == pytest.approx(0.5, abs=calm.dt) and hold == SETTLE_CALM_HOLD  # release's settle_time
    assert spent == pytest.approx(0.1 + SETTLE_CALM_HOLD)
    assert full.sim_steps - short.sim_steps == round((asked - spent) / calm.dt)
    assert short.exported_plan().duration == pytest.approx(full.exported_plan().duration)
    assert short.clock == pytest.approx(full.clock)
    assert [e[:2] for e in calm.events] == [e[:2] for e in waited.events]
