"""`clasp execute`'s pipeline: depth frame -> keypoints -> plan -> validate -> primitives -> TOPP-RA ->
trajectories in the robot's base frame, with no simulator.

Whole-plan mode plans the task on one frame and writes the whole trajectory (the paper's open loop).
Step mode is the simulated episode's closed loop (clasp_cli/loop/episode_loop.py) on a real robot: it
writes one grasp ... release cycle, waits for the camera frame taken after the robot played it, and
measures and decides from that frame exactly as in simulation (the same Observation, measures and
policy); the loop never reads anything a camera does not see.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from clasp_cli.dsl.keypoints import Keypoint, KeypointSet
from clasp_cli.garments.ontology import DESCRIPTORS
from clasp_cli.observation import (
    CarriedNames,
    Observation,
    SpreadMemory,
    carry_names,
    cloth_mask,
    ground_detections,
)
from clasp_cli.robot.depth_io import load_depth
from clasp_cli.robot.intrinsics import Intrinsics
from clasp_cli.robot.reproject import to_top_down
from clasp_cli.robot.transforms import invert
from clasp_cli.robot.workspace import Workspace


class ExecuteError(ValueError):
    """The inputs cannot make a trajectory (a frame, the workspace, the plan); the message says why."""


class FramesEnded(Exception):
    """Step mode: no next frame came (end of input): the session stops after the cycle it wrote."""


@dataclass
class CameraSetup:
    intrinsics: Intrinsics
    base_from_camera: np.ndarray  # the camera's optical frame in the robot's base frame


@dataclass
class FrameObserver:
    """Observations from real depth frames: re-projected into the detector's top-down view, detected,
    and back-projected to the task frame. `observe()` (the closed loop's, after a cycle) first hands the
    cycle to `on_cycle_end` (which writes its trajectory) and then waits for the next frame."""

    detector: Any  # clasp_cli.perception.detector.Detector (or anything with its detect())
    category: str
    camera: CameraSetup
    workspace: Workspace
    view: Any  # clasp_cli.sim.camera.Camera: the virtual top-down camera over the task frame's origin
    next_frames: Iterator[str] = field(default_factory=lambda: iter(()))
    on_cycle_end: Callable[[], None] | None = None
    frames_seen: list[str] = field(default_factory=list)
    spread: SpreadMemory = field(default_factory=SpreadMemory)  # the session is one episode
    carried: CarriedNames = field(default_factory=CarriedNames)

    def table_from_camera(self) -> np.ndarray:
        return invert(self.workspace.base_from_table()) @ self.camera.base_from_camera

    def observe_frame(self, path: str | Path) -> Observation:
        from clasp_cli.perception.preprocess import DepthError

        depth = load_depth(path)
        intr = self.camera.intrinsics
        if intr.width is not None and (intr.width, intr.height) != (depth.shape[1], depth.shape[0]):
            raise ExecuteError(
                f"{path}: a {depth.shape[1]}x{depth.shape[0]} frame, but the camera info is for "
                f"{intr.width}x{intr.height}: give the intrinsics of the camera that took it"
            )
        self.frames_seen.append(str(path))
        top = to_top_down(depth, intr, self.table_from_camera(), self.view)
        clearance = self.workspace.clearance_m
        try:
            keypoints = self.spread.detect(self.detector, top, self.category, self.view)
        except DepthError:
            # nothing on the table where the detector looks (the garment is on the bar or in the box)
            unseen = {n: Keypoint(u=0.0, v=0.0, visible=False, score=0.0) for n in DESCRIPTORS[self.category]}
            size = (int(top.shape[1]), int(top.shape[0]))
            empty = KeypointSet(garment=self.category, image_size=size, keypoints=unseen)
            return Observation(top, empty, {}, self.view, clearance=clearance)
        mask = cloth_mask(top, self.view, clearance)
        points, snapped = ground_detections(keypoints, top, self.view, mask)
        observation = Observation(top, keypoints, points, self.view, clearance=clearance, snapped=snapped)
        return carry_names(self.carried, self.detector, observation, mask)

    def after_cycle(self, moves) -> None:
        """The closed loop's report of a played cycle (observation.CarriedNames)."""
        self.carried.after_cycle(moves)

    def held_still(self) -> None:
        """The closed loop's report of a cycle that moved nothing (observation.CarriedNames)."""
        self.carried.held_still()

    def observe(self, scene=None) -> Observation:
        if self.on_cycle_end is not None:
            self.on_cycle_end()
        try:
            path = next(self.next_frames)
        except StopIteration:
            raise FramesEnded() from None
        return self.observe_frame(path)


@dataclass
class RobotEpisodeSpec:
    """What the closed loop reads of its episode spec (episode.EpisodeSpec's fields it uses)."""

    task: Any  # LoadedTask, its scene taken from the workspace
    instruction: str
    open_loop: bool = False
    audit_coverage: bool = False  # no particles on a robot: never


@dataclass
class ExecuteResult:
    task: str
    instruction: str
    mode: str  # "plan" (whole plan, open loop) or "step" (closed loop, one cycle per frame)
    plan_text: str
    observation: Observation
    cycles: list[dict[str, Any]] = field(default_factory=list)
    loop: dict[str, Any] = field(default_factory=dict)
    stopped: str = ""
    trajectory: Any = None  # motion.ArmPlan in the task frame: everything written
    cycle_plans: list[Any] = field(default_factory=list)  # one ArmPlan per written cycle
    joint_plans: list[Any] = field(default_factory=list)  # robot/joint_space.py JointPlan per cycle
    frames: list[str] = field(default_factory=list)
    timings: dict[str, float] = field(default_factory=dict)
    planning: dict[str, Any] = field(default_factory=dict)


def task_in_workspace(loaded, workspace: Workspace, only_used: bool = False):
    """The task with the workspace's receptacles instead of the task file's (the real cell's poses);
    `only_used`: only those the task uses (a simulated cell: a fold's scene gets no box or hanger)."""
    from dataclasses import replace as dc_replace

    task = loaded.task
    scene = workspace.scene()
    missing = [name for name in task.scene.receptacles() if name not in scene.receptacles()]
    if missing:
        raise ExecuteError(
            f"task {task.id} needs a {missing[0]}, and the workspace has none: add `{missing[0]}:` (its "
            "pose in the task frame) to the workspace file"
        )
    if only_used:
        unused = [name for name in scene.receptacles() if name not in task.scene.receptacles()]
        scene = scene.model_copy(update={name: None for name in unused})
    return dc_replace(loaded, task=task.model_copy(update={"scene": scene}))


def run_execute(
    loaded,
    instruction: str,
    workspace: Workspace,
    observer: FrameObserver,
    first_frame: str | Path,
    planner_name: str = "embedded",
    planner_options: dict | None = None,
    plan=None,
    step_mode: bool = False,
    max_cycles: int | None = None,
    on_cycle_written: Callable[[int, Any, Any], None] | None = None,
    on_cycle: Callable[[dict], None] | None = None,
    kinematics=None,
) -> ExecuteResult:
    """Plan and time the task on real frames; `on_cycle_written(n, plan, joints)` gets each cycle's
    task-frame ArmPlan (and its JointPlan when `kinematics`, a robot/kinematics.py DualArm, is given)
    as soon as it is complete: in step mode, before the next frame is waited for. A cycle the arms
    cannot play raises RobotMotionError before it is handed on."""
    from clasp_cli.dsl.checker import CheckContext, check_plan
    from clasp_cli.dsl.diagnostics import DslError
    from clasp_cli.dsl.loop_policy import policy_for
    from clasp_cli.dsl.plan_text import plan_to_text
    from clasp_cli.episode import _Clock, _planning_summary, first_plan
    from clasp_cli.execution import Executor
    from clasp_cli.loop.flat_estimate import FlatEstimate
    from clasp_cli.motion import ArmPlan, MotionLimits
    from clasp_cli.robot.recorder import RecordingRobot

    loaded = task_in_workspace(loaded, workspace)
    task = loaded.task
    clock = _Clock()
    with clock.stage("observe"):
        observation = observer.observe_frame(first_frame)
    spec = RobotEpisodeSpec(loaded, instruction, open_loop=not step_mode)
    policy = policy_for(task.family, task.loop, max_cycles=max_cycles)
    planning: dict[str, Any] = {}
    with clock.stage("plan"):
        options = dict(planner_options or {})
        if planner_name == "embedded":
            options.setdefault("camera_width_m", observation.table_width_m)
        from clasp_cli.planning import make_planner

        planner = make_planner(planner_name, **options)
        if plan is None:
            first = first_plan(spec, planner, policy, observation)
            plan, planning = first.plan, _planning_summary(first.record)
    diagnostics = check_plan(plan, CheckContext(scene=task.scene, keypoints=observation.keypoints))
    errors = [d for d in diagnostics if d.is_error]
    if errors:
        raise DslError(errors)

    dt = 1.0 / workspace.control_rate_hz
    home, floor = workspace.home(), task.scene.floor_z()
    robot = RecordingRobot.for_garment(task.garment, dt, observer.view, home, floor)
    executor = Executor(robot, limits=MotionLimits.uniform(), skip_free_travel=True)
    estimate = FlatEstimate(task.garment)
    estimate.update(observation)
    result = ExecuteResult(task.id, instruction, "step" if step_mode else "plan", plan_to_text(plan),
                           observation, planning=planning, timings=clock.timings)  # fmt: skip
    marks = {"cycle_start": 0}
    labels: list[str] = []  # the plan step each recorded chunk belongs to (for located errors)
    now = {"step": "setup"}

    def on_step(index: int, total: int, step) -> None:
        from clasp_cli.dsl.plan_text import step_text

        where = f"cycle {len(result.cycle_plans) + 1}, " if step_mode else ""
        now["step"] = f"{where}step {index + 1}/{total} ({step_text(step)})"

    def close_cycle() -> None:
        labels.extend([now["step"]] * (len(executor.record) - len(labels)))
        start = marks["cycle_start"]
        played = executor.record[start:]
        marks["cycle_start"] = len(executor.record)
        if not played:
            return
        cycle_plan = ArmPlan.concat(played)
        joints = None
        if kinematics is not None:
            from clasp_cli.robot.joint_space import to_joint_space

            last = result.joint_plans[-1] if result.joint_plans else None
            begin = {arm: t.positions[-1] for arm, t in last.trajectories.items()} if last else None
            joints = to_joint_space(played, labels[start:], kinematics, workspace.base_from_table(),
                                    executor.limits, begin)  # fmt: skip
            result.joint_plans.append(joints)
        result.cycle_plans.append(cycle_plan)
        if on_cycle_written is not None:
            on_cycle_written(len(result.cycle_plans), cycle_plan, joints)

    started = time.perf_counter()
    with clock.stage("execute"):
        if step_mode:
            from clasp_cli.loop.episode_loop import ClosedLoop

            observer.on_cycle_end = close_cycle
            loop = ClosedLoop(spec, policy, robot, observer, executor, estimate, clock, planner, on_step,
                              on_cycle, library=workspace.primitives())  # fmt: skip
            try:
                failure = loop.run(plan, observation)
                result.stopped = failure or loop.stop_reason
            except FramesEnded:
                result.stopped = "no next frame: stopped after the cycle written last"
            result.cycles, result.loop = loop.records, loop.summary()
        else:
            library = workspace.primitives()
            result.stopped = _play_whole(plan, observation, task, executor, estimate, labels, library)
            close_cycle()
            result.loop = {"mode": "open"}
    result.timings["wall"] = time.perf_counter() - started
    result.frames = list(observer.frames_seen)
    result.trajectory = ArmPlan.concat(result.cycle_plans) if result.cycle_plans else None
    return result


def _play_whole(plan, observation: Observation, task, executor, estimate, labels: list[str], library) -> str:
    """Every step of the plan, grounded on the one observation (nothing new can be seen)."""
    from clasp_cli.execution import ExecutionFailed
    from clasp_cli.primitives import ArmState, ExpandContext, Grounding, PrimitiveError, expand_step

    grounding = Grounding(
        observation.points, task.scene, flat=estimate.layout(), surface=observation.mask_points()
    )
    state = ArmState(positions=executor.positions())
    from clasp_cli.dsl.plan_text import step_text

    for index, step in enumerate(plan.steps):
        try:
            context = ExpandContext(library[step.primitive], grounding, state, task.family)
            executor.play(expand_step(step, context))
        except (PrimitiveError, ExecutionFailed) as exc:
            raise ExecuteError(f"step {index + 1} ({step.primitive}): {exc}") from None
        # plan.clasp (plan_to_text) has the instruction (if any) and the garment line before the steps
        line = index + 1 + (2 if plan.instruction else 1)
        label = f"step {index + 1} (plan.clasp line {line}: {step_text(step)})"
        labels.extend([label] * (len(executor.record) - len(labels)))
    return "the plan is done"
