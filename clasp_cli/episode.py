"""One episode, end to end: observe -> keypoints -> plan -> validate -> execute -> measure.

`clasp run`, `clasp bench` and library users all call `run_episode`; each stage is a call into one
package, in dependency order, so the walk reads top to bottom.
"""

from __future__ import annotations

import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from clasp_cli.dsl.checker import CheckContext, check_plan
from clasp_cli.dsl.diagnostics import Diagnostic
from clasp_cli.dsl.files import LoadedTask
from clasp_cli.dsl.keypoints import KeypointSet
from clasp_cli.dsl.models import Plan
from clasp_cli.dsl.primitive_spec import default_primitives
from clasp_cli.dsl.task_spec import HangCriterion, PlaceCriterion

KeypointSource = Literal["oracle", "model"]


@dataclass
class EpisodeSpec:
    """What to run. Either `plan` is given, or `planner` makes one from the instruction."""

    task: LoadedTask
    instruction: str
    seed: int = 0
    variant: int | None = None  # None: drawn from the task's split (train for seen, test for unseen)
    keypoints: KeypointSource = "oracle"
    planner: str = "embedded"
    planner_options: dict[str, Any] = field(default_factory=dict)
    plan: Plan | None = None
    reobserve: bool = True  # ground each new grasp on a fresh observation (closed loop over grasps)
    record_frames: bool = False
    frame_every: int = 12  # simulation steps per recorded frame
    initial_state: str | None = None  # override the task's
    resolution: float | None = None  # garment node spacing in metres (None: the garments' default)


@dataclass
class EpisodeResult:
    success: bool
    reason: str
    task: str
    garment: str
    variant: int
    split: str
    seed: int
    metric: dict[str, float] = field(default_factory=dict)
    timings: dict[str, float] = field(default_factory=dict)
    plan_text: str | None = None
    diagnostics: list[Diagnostic] = field(default_factory=list)
    keypoints: KeypointSet | None = None
    depth_before: np.ndarray | None = None
    depth_after: np.ndarray | None = None
    keypoints_after: KeypointSet | None = None
    frames: list[np.ndarray] = field(default_factory=list)
    trajectory: Any = None  # motion.ArmPlan of what was played
    sim_steps: int = 0
    stage: str = "done"  # where it ended: plan, validate, execute, evaluate, done
    keypoint_source: str = "oracle"  # oracle (simulator ground truth) or model (the detector)

    def record(self) -> dict[str, Any]:
        """The JSON-able result record (result.json, one bench line)."""
        from clasp_cli import __version__

        return {
            "task": self.task,
            "garment": self.garment,
            "variant": self.variant,
            "split": self.split,
            "seed": self.seed,
            "success": self.success,
            "reason": self.reason,
            "stage": self.stage,
            "metric": self.metric,
            "timings": {k: round(v, 4) for k, v in self.timings.items()},
            "sim_steps": self.sim_steps,
            "keypoint_source": self.keypoint_source,
            "plan": self.plan_text,
            "diagnostics": [d.to_dict() for d in self.diagnostics],
            "versions": _versions(__version__),
        }


def _versions(clasp_version: str) -> dict[str, str]:
    import importlib.metadata as md

    out = {"clasp": clasp_version}
    for name in ("pybullet", "toppra", "numpy"):
        try:
            out[name] = md.version(name)
        except md.PackageNotFoundError:
            out[name] = "missing"
    return out


class _Clock:
    """Wall time per stage; a stage nested in another (re-observing during execution) is counted once,
    under its own name, and not also under the enclosing stage."""

    def __init__(self) -> None:
        self.timings: dict[str, float] = {}
        self._stack: list[str] = []

    @contextmanager
    def stage(self, name: str):
        start = time.perf_counter()
        self._stack.append(name)
        try:
            yield
        finally:
            self._stack.pop()
            elapsed = time.perf_counter() - start
            self.timings[name] = self.timings.get(name, 0.0) + elapsed
            if self._stack:
                parent = self._stack[-1]
                self.timings[parent] = self.timings.get(parent, 0.0) - elapsed


def _record_motion(result: EpisodeResult, executor) -> None:
    """What was played: simulation steps and the trajectory to export (None if it cannot be joined)."""
    result.sim_steps = executor.sim_steps
    try:
        result.trajectory = executor.exported_plan()
    except ValueError:  # a gripper held back by the workspace leaves a gap the export format cannot hold
        result.trajectory = None


def choose_variant(garment: str, split: str, seed: int) -> int:
    """A garment instance for this seed: test instances for unseen-object tasks, train instances else."""
    from clasp_cli.garments import variants

    pool = variants(garment, "test" if split == "unseen" else "train")
    return int(np.random.default_rng(seed).choice(pool))


def run_episode(spec: EpisodeSpec, on_step=None) -> EpisodeResult:
    """Run one episode. `on_step(index, total, step)` is called before each plan step (progress)."""
    from clasp_cli import evaluation
    from clasp_cli.dsl.plan_text import plan_to_text
    from clasp_cli.execution import ExecutionFailed, Executor
    from clasp_cli.garments import make_garment
    from clasp_cli.observation import make_observer
    from clasp_cli.primitives import HOME, ArmState, ExpandContext, Grounding, PrimitiveError, expand_step
    from clasp_cli.sim import ClothScene

    task = spec.task.task
    clock = _Clock()
    variant = (
        spec.variant if spec.variant is not None else choose_variant(task.garment, task.split, spec.seed)
    )
    result = EpisodeResult(
        False,
        "",
        task.id,
        task.garment,
        variant,
        task.split,
        spec.seed,
        timings=clock.timings,
        keypoint_source=spec.keypoints,
    )
    with clock.stage("setup"):
        mesh = (
            make_garment(task.garment, variant)
            if spec.resolution is None
            else make_garment(task.garment, variant, spec.resolution)
        )
        scene = ClothScene(task.scene, mesh, spec.initial_state or task.initial_state, seed=spec.seed)
    try:
        scene.set_gripper_positions({arm: pos for arm, pos in HOME.items()})
        observer = make_observer(spec.keypoints)
        with clock.stage("observe"):
            depth, keypoints, points = observer.observe(scene)
        result.depth_before, result.keypoints = depth, keypoints

        with clock.stage("plan"):
            plan = spec.plan
            if plan is None:
                from clasp_cli.dsl.task_library import default_tasks
                from clasp_cli.planning import PlanningError, make_planner

                try:
                    planner = make_planner(spec.planner, **spec.planner_options)
                    plan = planner.plan(
                        spec.instruction, task.garment, keypoints, default_tasks(), task.scene
                    ).plan
                except PlanningError as exc:
                    result.stage, result.reason, result.diagnostics = "plan", exc.message, exc.diagnostics
                    return result
        result.plan_text = plan_to_text(plan)

        with clock.stage("validate"):
            diagnostics = check_plan(plan, CheckContext(scene=task.scene, keypoints=keypoints))
        result.diagnostics = diagnostics
        if any(d.is_error for d in diagnostics):
            result.stage = "validate"
            result.reason = "the plan does not validate: " + diagnostics[0].message
            return result

        library = default_primitives()
        state = ArmState(
            positions={a: np.array(p, dtype=float) for a, p in scene.gripper_positions().items()}
        )
        grounding = Grounding(points, task.scene)
        frames: list[np.ndarray] = result.frames
        executor = Executor(
            scene,
            frame_every=spec.frame_every if spec.record_frames else 0,
            on_frame=(lambda: frames.append(scene.observe())) if spec.record_frames else None,
        )
        if spec.record_frames:
            frames.append(depth)
        with clock.stage("execute"):
            for index, step in enumerate(plan.steps):
                if on_step is not None:
                    on_step(index, len(plan.steps), step)
                if spec.reobserve and index > 0 and step.primitive == "grasp" and not state.held:
                    with clock.stage("observe"):
                        _, _, points = observer.observe(scene)
                    grounding = Grounding(points, task.scene)
                try:
                    phases = expand_step(step, ExpandContext(library[step.primitive], grounding, state))
                    executor.play(phases)
                except (PrimitiveError, ExecutionFailed) as exc:
                    result.stage, result.reason = "execute", f"step {index + 1} ({step.primitive}): {exc}"
                    _record_motion(result, executor)
                    return result
            _record_motion(result, executor)
            settle = (
                task.success.settle_time if isinstance(task.success, (HangCriterion, PlaceCriterion)) else 0.5
            )
            scene.settle(settle)
            if not scene.status.ok:
                result.stage, result.reason = (
                    "execute",
                    f"simulation failed while settling: {scene.status.reason}",
                )
                return result

        with clock.stage("evaluate"):
            nodes = scene.node_positions()
            flat = mesh.vertices.copy()
            flat[:, 2] = scene.rest_height
            flat_kps = {k: flat[i] for k, i in mesh.keypoint_vertices.items()}
            outcome = evaluation.evaluate(task, nodes, flat, flat_kps, box_floor_z=scene.box_floor_z)
        result.success, result.reason, result.metric = outcome.success, outcome.reason, outcome.values
        result.depth_after, result.keypoints_after, _ = observer.observe(scene)
        result.stage = "done"
        return result
    finally:
        scene.close()
