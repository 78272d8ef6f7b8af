"""One episode, end to end: observe -> keypoints -> plan -> validate -> execute -> measure.

`clasp run`, `clasp bench` and library users all call `run_episode`; each stage is a call into one
package, in dependency order, so the walk reads top to bottom.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal

import numpy as np

from clasp_cli.dsl.checker import CheckContext, check_plan
from clasp_cli.dsl.diagnostics import Diagnostic
from clasp_cli.dsl.files import LoadedTask
from clasp_cli.dsl.keypoints import KeypointSet
from clasp_cli.dsl.models import Plan
from clasp_cli.dsl.primitive_spec import default_primitives
from clasp_cli.sim import DEFAULT_BACKEND

if TYPE_CHECKING:
    from clasp_cli.sim.protocol import ExecutionBackend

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
    reobserve: bool = True  # open loop: ground each new grasp on a fresh observation
    open_loop: bool = False  # the paper's execution: the whole plan, no measuring or deciding
    max_cycles: int | None = None  # closed loop: override the task family's cycle budget
    # also record the simulator's truth per cycle: true coverage, seen keypoints' errors (analysis only)
    audit_coverage: bool = False
    record_frames: bool = False
    frame_every: int = 12  # simulation steps per recorded frame
    initial_state: str | None = None  # override the task's
    resolution: float | None = None  # garment node spacing in metres (None: the garments' default)
    backend: str = DEFAULT_BACKEND  # cloth physics engine (clasp_cli/sim/backends.py)
    # the primitive library plays are expanded with (None: the simulator's, primitives/*.yaml); a robot
    # cell's own parameters with `clasp run --arms` (robot/workspace.py primitive_parameters)
    primitives: Any = None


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
    frame_captions: list[str] = field(default_factory=list)  # the step each frame was taken during
    frame_times: list[float] = field(default_factory=list)  # each frame's time on the motion's clock
    motion: list[Any] = field(default_factory=list)  # the ArmPlan of each primitive phase played, in order
    motion_labels: list[str] = field(default_factory=list)  # the plan step each of them belongs to
    camera: Any = None  # the simulator's camera (sim/camera.py) the frames were taken with
    trajectory: Any = None  # motion.ArmPlan of what was played
    sim_steps: int = 0  # simulation steps played: the plan, its settles and the settle before the verdict
    stage: str = "done"  # where it ended: setup, plan, validate, execute, evaluate, done
    keypoint_source: str = "oracle"  # oracle (simulator ground truth) or model (the detector)
    cycles: list[dict[str, Any]] = field(default_factory=list)  # closed loop: one record per cycle
    loop: dict[str, Any] = field(default_factory=dict)  # closed loop: policy and why it stopped
    criterion_source: str = "task"  # "task": a task file's criterion; "derived": from the instruction
    planning: dict[str, Any] = field(default_factory=dict)  # the first plan's record: notes, warnings...

    def record(self) -> dict[str, Any]:
        """The JSON-able result record (result.json, one bench line)."""
        from clasp_cli.provenance import provenance

        return {
            "task": self.task,
            "criterion_source": self.criterion_source,
            "planning": self.planning,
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
            "loop": self.loop,
            "cycles": self.cycles,
            "diagnostics": [d.to_dict() for d in self.diagnostics],
            "versions": provenance(),
        }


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


def _label_motion(result: EpisodeResult, executor, label: str) -> None:
    """Name the phases played since the last call after the plan step they were played for (the
    phases themselves are taken at the end: a gripper op still adds its event to the last one)."""
    result.motion_labels.extend([label] * (len(executor.record) - len(result.motion_labels)))


def _record_motion(result: EpisodeResult, executor, label: str = "") -> None:
    """What was played: simulation steps and the trajectory to export (None if it cannot be joined)."""
    result.sim_steps = executor.sim_steps
    _label_motion(result, executor, label)
    result.motion = list(executor.record)
    try:
        result.trajectory = executor.exported_plan()
    except ValueError:  # a gripper held back by the workspace leaves a gap the export format cannot hold
        result.trajectory = None


def choose_variant(garment: str, split: str, seed: int) -> int:
    """A garment instance for this seed: test instances for unseen-object tasks, train instances else."""
    from clasp_cli.garments import variants

    pool = variants(garment, "test" if split == "unseen" else "train")
    return int(np.random.default_rng(seed).choice(pool))


def run_episode(
    spec: EpisodeSpec,
    on_step=None,
    on_cycle=None,
    make_scene: Callable[..., ExecutionBackend] | None = None,
) -> EpisodeResult:
    """Run one episode.

    `on_step(index, total, step)` is called before each plan step and `on_cycle(record)` after each
    closed-loop cycle (progress). `make_scene(task, mesh, state, seed)` builds the backend (default: the
    PyBullet ClothScene; tests pass a kinematic stand-in).
    """
    from clasp_cli import evaluation
    from clasp_cli.dsl.loop_policy import policy_for
    from clasp_cli.dsl.plan_text import plan_to_text
    from clasp_cli.garments import make_garment
    from clasp_cli.loop.flat_estimate import FlatEstimate
    from clasp_cli.observation import make_observer
    from clasp_cli.primitives import HOME
    from clasp_cli.sim.backends import garment_spacing as backend_spacing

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
        criterion_source="derived" if str(spec.task.path) == "<derived>" else "task",
    )
    policy = policy_for(task.family, task.loop, max_cycles=spec.max_cycles)
    with clock.stage("setup"):
        spacing = spec.resolution
        if spacing is None:  # the engine's choice for the family, else the garments' default
            spacing = backend_spacing(spec.backend, task.family)
        mesh = (
            make_garment(task.garment, variant)
            if spacing is None
            else make_garment(task.garment, variant, spacing)
        )
        state_name = spec.initial_state or task.initial_state
        scene: ExecutionBackend
        if make_scene is None:
            from clasp_cli.sim import ClothScene

            scene = ClothScene(
                task.scene, mesh, state_name, seed=spec.seed, backend=spec.backend, family=task.family
            )
        else:
            scene = make_scene(task, mesh, state_name, spec.seed)
    try:
        if not scene.status.ok:  # preparing the initial state (crumpling) already tripped the guard
            result.stage = "setup"
            result.reason = f"the {state_name} initial state did not simulate stably: {scene.status.reason}"
            return result
        scene.set_gripper_positions({arm: pos for arm, pos in HOME.items()})
        observer = make_observer(spec.keypoints)
        with clock.stage("observe"):
            observation = observer.observe(scene)
        # The task's words name keypoints as the robot first sees them: a towel turned by 90 degrees calls
        # another corner "top left" (garments/naming.py), and the criterion must mean the same one.
        names_at_start = scene.keypoint_names()
        result.depth_before, result.keypoints = observation.depth, observation.keypoints
        estimate = FlatEstimate(task.garment)
        estimate.update(observation)

        with clock.stage("plan"):
            from clasp_cli.planning import PlanningError

            plan, planner = spec.plan, None
            try:
                if plan is None or (not spec.open_loop and policy.mode == "until_done"):
                    planner = _make_planner(spec, observation)
                if plan is None:
                    first = first_plan(spec, planner, policy, observation)
                    plan, result.planning = first.plan, _planning_summary(first.record)
            except PlanningError as exc:
                result.stage, result.reason, result.diagnostics = "plan", exc.message, exc.diagnostics
                return result
        result.plan_text = plan_to_text(plan)

        with clock.stage("validate"):
            diagnostics = check_plan(plan, CheckContext(scene=task.scene, keypoints=observation.keypoints))
        result.diagnostics = diagnostics
        if any(d.is_error for d in diagnostics):
            result.stage = "validate"
            result.reason = "the plan does not validate: " + diagnostics[0].message
            return result

        from clasp_cli.execution import Executor, settle_for_judging
        from clasp_cli.sim.backends import settles_until_calm

        frames: list[np.ndarray] = result.frames
        now = {"step": "observed: planning"}  # what the GIF's caption says while a frame is taken

        def take_frame() -> None:
            frames.append(scene.observe())
            result.frame_captions.append(now["step"])
            result.frame_times.append(executor.clock)

        executor = Executor(
            scene,
            frame_every=spec.frame_every if spec.record_frames else 0,
            on_frame=take_frame if spec.record_frames else None,
            settle_until_calm=settles_until_calm(spec.backend),
        )
        result.camera = getattr(scene, "camera", None)
        if spec.record_frames:
            frames.append(observation.depth)
            result.frame_captions.append(now["step"])
            result.frame_times.append(0.0)
        user_on_step = on_step

        def on_step(index, total, step):  # noqa: F811 - the caller's callback, plus the caption
            from clasp_cli.dsl.plan_text import step_text

            _label_motion(result, executor, now["step"])  # what was played so far, by the step before
            now["step"] = f"step {index + 1}/{total}: {step_text(step)}"
            if user_on_step is not None:
                user_on_step(index, total, step)

        with clock.stage("execute"):
            if not spec.open_loop:
                from clasp_cli.loop.episode_loop import ClosedLoop

                loop = ClosedLoop(spec, policy, scene, observer, executor, estimate, clock, planner, on_step,
                                  on_cycle, library=spec.primitives)  # fmt: skip
                audit = None
                if spec.audit_coverage:  # what the detector got wrong on the look the plan was made on
                    from clasp_cli.loop.episode_loop import keypoint_audit

                    audit = keypoint_audit(scene, observation)
                failure = loop.run(plan, observation)
                result.cycles, result.loop = loop.records, loop.summary()
                if audit is not None:
                    result.loop["initial_audit"] = audit
            else:
                failure = _open_loop(
                    spec, plan, scene, observation, observer, executor, estimate, clock, on_step
                )
                result.loop = {"mode": "open"}
            _record_motion(result, executor, now["step"])
            if failure:
                result.stage, result.reason = "execute", failure
                return result
            calm = executor.settle_until_calm
            settled = settle_for_judging(scene, evaluation.settle_time(task), until_calm=calm)
            result.sim_steps += int(round(settled / scene.dt))  # the steps of an episode's whole cost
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
            flat_kps = {names_at_start.get(k, k): flat[i] for k, i in mesh.keypoint_vertices.items()}
            outcome = evaluation.evaluate(task, nodes, flat, flat_kps, box_floor_z=scene.box_floor_z)
        result.success, result.reason, result.metric = outcome.success, outcome.reason, outcome.values
        after = observer.observe(scene)
        result.depth_after, result.keypoints_after = after.depth, after.keypoints
        result.stage = "done"
        return result
    finally:
        scene.close()


def _make_planner(spec: EpisodeSpec, observation):
    """The episode's planner; the embedded one measures lengths in the observation's real image scale."""
    from clasp_cli.planning import make_planner

    options = dict(spec.planner_options)
    if spec.planner == "embedded":
        options.setdefault("camera_width_m", observation.table_width_m)
    return make_planner(spec.planner, **options)


def _planning_summary(record) -> dict[str, Any]:
    """What result.json keeps of the planner's record: who planned, what it noted and warned, its
    settings (the LLM's server and the constraint applied; never a key), not the whole conversation."""
    return {
        "planner": record.planner,
        "notes": list(record.notes),
        "warnings": list(record.warnings),
        "settings": dict(record.settings),
    }


def first_plan(spec: EpisodeSpec, planner, policy, observation):
    """The plan to start from: the whole plan (open loop, or a family that follows its plan), or the
    first cycle from the observation (a family the closed loop plans cycle by cycle)."""
    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.planning.base import ReplanRequest

    task = spec.task.task
    if not spec.open_loop and policy.mode == "until_done":
        request = ReplanRequest(spec.instruction, task.garment, task.family, observation, task.scene)
        return planner.replan(request)
    return planner.plan(spec.instruction, task.garment, observation.keypoints, default_tasks(), task.scene)


def _open_loop(spec, plan, scene, observation, observer, executor, estimate, clock, on_step) -> str:
    """The paper's execution: every step in order; a fresh observation grounds each new grasp. Returns
    why it stopped early ('' when the plan ran to its end)."""
    from clasp_cli.dsl.models import KeypointArg
    from clasp_cli.execution import ExecutionFailed
    from clasp_cli.loop.plan_frame import targets_now
    from clasp_cli.primitives import ArmState, ExpandContext, Grounding, PrimitiveError, expand_step

    library = spec.primitives if spec.primitives is not None else default_primitives()
    task = spec.task.task
    state = ArmState(positions={a: np.array(p, dtype=float) for a, p in scene.gripper_positions().items()})
    planned_on = observation
    grounding = targets = Grounding(
        observation.points, task.scene, flat=estimate.layout(), surface=observation.mask_points()
    )
    carried: set[str] = set()  # keypoints grasped so far: moved by the plan itself (loop/plan_frame.py)
    for index, step in enumerate(plan.steps):
        if on_step is not None:
            on_step(index, len(plan.steps), step)
        acquires = library[step.primitive].effect == "acquire"
        if spec.reobserve and index > 0 and acquires and not state.held:
            with clock.stage("observe"):
                observation = observer.observe(scene)
            estimate.update(observation)
            # contact points from this observation, targets as the plan meant them (loop/plan_frame.py)
            planned = targets_now(planned_on, observation, carried)
            grounding = Grounding(
                observation.points,
                task.scene,
                flat=estimate.layout(),
                planned_points=planned,
                surface=observation.mask_points(),
            )
            targets = Grounding(planned, task.scene, flat=estimate.layout())
        if acquires:
            carried.update(a.name for a in step.args if isinstance(a, KeypointArg))
        try:
            use = targets if step.primitive == "moveto" else grounding
            phases = expand_step(step, ExpandContext(library[step.primitive], use, state, task.family))
            executor.play(phases)
        except (PrimitiveError, ExecutionFailed) as exc:
            return f"step {index + 1} ({step.primitive}): {exc}"
    return ""
