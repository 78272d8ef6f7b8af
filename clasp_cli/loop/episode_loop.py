"""The closed loop of an episode: cycle by cycle, observe, measure, decide (docs/loop.md).

It reads the scene only through the observer (depth and keypoints) and drives it only through the
executor; simulator particles are never read here, so the same loop runs a real robot.
"""

from __future__ import annotations

import time
from typing import TYPE_CHECKING, Any

import numpy as np

from clasp_cli.dsl.checker import CheckContext, check_plan
from clasp_cli.dsl.loop_policy import LoopPolicy
from clasp_cli.dsl.models import AcrossArg, BetweenArg, KeypointArg, Plan, ReceptacleArg, Step
from clasp_cli.dsl.plan_text import step_text
from clasp_cli.dsl.primitive_spec import default_primitives
from clasp_cli.loop.cycles import split_cycles
from clasp_cli.loop.decide import Decision, LoopState, decide, note_progress
from clasp_cli.loop.flat_estimate import FlatEstimate
from clasp_cli.loop.measures import CycleMeasure, measure_cycle
from clasp_cli.loop.plan_frame import targets_now
from clasp_cli.observation import Observation, Observer

if TYPE_CHECKING:  # at run time, imported inside the methods that use them (as before)
    from clasp_cli.execution import Executor
    from clasp_cli.primitives import Grounding
    from clasp_cli.sim.protocol import ExecutionBackend


class ClosedLoop:
    def __init__(self, spec, policy: LoopPolicy, scene: ExecutionBackend, observer: Observer,
                 executor: Executor, estimate: FlatEstimate, clock, planner=None, on_step=None,
                 on_cycle=None, library=None):  # fmt: skip
        self.spec, self.policy, self.scene, self.observer = spec, policy, scene, observer
        self.executor, self.estimate, self.clock = executor, estimate, clock
        self.on_step, self.on_cycle = on_step, on_cycle
        self.task = spec.task.task
        self.library = library if library is not None else default_primitives()  # a robot cell's own
        self.records: list[dict[str, Any]] = []
        self.state = LoopState()
        self.stop_reason = ""
        self.planner = planner  # asked for the rest of the task (until_done); None: follow the plan only
        # a correction's target, grounded before the cycle that missed it
        self._target_grounding: Grounding | None = None
        self._still_held: dict[str, str] = {}  # arm -> label, held on from a snagged cycle
        # ArmState.over_bar of a snagged cycle
        self._still_over_bar: tuple[np.ndarray, np.ndarray, float] | None = None
        self._drapes_seen = 0  # executor drape readings already in a cycle record
        # per plan observation, the keypoints its cycles have grasped: moved by the plan itself
        self._carried: list[tuple[Observation, set[str]]] = []

    # ----- the loop -------------------------------------------------------------------------------
    def run(self, plan: Plan, observation: Observation) -> str:
        """Execute until the policy stops; returns why execution failed ('' when it did not)."""
        from clasp_cli.execution import ExecutionFailed, GraspFailed, Snagged
        from clasp_cli.primitives import PrimitiveError

        # each queued cycle: its steps, what kind of cycle, and the observation its plan was made on
        queue = [(c, "plan", observation) for c in split_cycles(plan.steps, self.library)]
        self.state.best_area = observation.covered_area()
        while queue:
            steps, kind, planned_on = queue.pop(0)
            started, sim_before = time.perf_counter(), self.executor.sim_steps
            try:
                targets = self._play(steps, observation, planned_on)
            except GraspFailed as exc:
                self._let_go()
                getattr(self.observer, "held_still", lambda: None)()  # the cloth did not move
                observation = self._observe()
                decision = decide(self.policy, self.state, None, len(queue), grasp_failed=True)
                self._record(kind, steps, None, decision, started, sim_before, error=str(exc))
                if decision.action == "retry":
                    self.state.retries += 1
                    queue.insert(0, (steps, "retry", planned_on))
                    continue
                return f"cycle {self.state.cycles}: {exc}"
            except Snagged as exc:
                observation = self._observe()
                decision = decide(self.policy, self.state, None, len(queue), snagged=str(exc))
                self._record(kind, steps, None, decision, started, sim_before, observation=observation,
                             error=str(exc))  # fmt: skip
                if decision.action == "retry":
                    self.state.retries += 1
                    redrape = [Step(primitive="moveto", args=[ReceptacleArg(name="hanger")]),
                               Step(primitive="release", args=[])]  # fmt: skip
                    queue.insert(0, (redrape, "redrape", planned_on))
                    continue
                return f"cycle {self.state.cycles} ({kind}): {decision.why}"
            except (PrimitiveError, ExecutionFailed) as exc:
                self._record(kind, steps, None, Decision("stop", "execution failed"), started, sim_before,
                             error=str(exc))  # fmt: skip
                return f"cycle {self.state.cycles} ({kind}): {exc}"
            before, observation = observation, self._observe()
            reference = self.estimate.reference_area()
            measure = measure_cycle(before, observation, reference, targets, self.estimate.looks_flat)
            belief = grasp_belief(steps, planned_on)
            note_progress(self.policy, self.state, observation.covered_area(), reference, belief)
            decision = decide(self.policy, self.state, measure, len(queue))
            if decision.action == "stop" and self.policy.mode == "until_done" and queue:
                queue = []  # the goal is met (or progress stalled): the rest of the plan is not needed
            self._record(kind, steps, measure, decision, started, sim_before, observation=observation,
                         belief=belief)  # fmt: skip
            if decision.action == "stop":
                self.stop_reason = decision.why
                break
            if decision.action == "correct" and self.policy.mode == "until_done":
                self.state.corrections += 1
                correction = self._replan(observation, correct=True)
                if not correction:
                    self.stop_reason = f"{decision.why.split(':')[0]}; {self.stop_reason}"
                    break
                queue.insert(0, (correction, "correction", observation))
            elif decision.action == "correct":
                self.state.corrections += 1
                queue.insert(0, (self._correction(decision, targets, observation), "correction", observation))
            elif not queue and self.policy.mode == "until_done":
                next_steps = self._replan(observation)
                if not next_steps:
                    break
                queue.append((next_steps, "replan", observation))
        else:
            self.stop_reason = self.stop_reason or "the plan is done"
        return ""

    # ----- one cycle ------------------------------------------------------------------------------
    def _play(
        self, steps: list[Step], observation: Observation, planned_on: Observation
    ) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Play a cycle: contact points grounded on `observation`, targets on where the plan made on
        `planned_on` meant them now (clasp_cli/loop/plan_frame.py). Returns, for measuring, the keypoint
        targets its moveto steps aimed at and where each gripper opened (held label -> (target, opened
        at))."""
        from clasp_cli.execution import Snagged
        from clasp_cli.primitives import ArmState, ExpandContext, Grounding, expand_step

        self.state.cycles += 1
        grounding = Grounding(
            observation.points,
            self.task.scene,
            flat=self.estimate.layout(),
            trusted=set(observation.visible()),
            surface=observation.mask_points(),
        )
        carried = self._carried_since(planned_on)
        if planned_on is not observation:  # the plan is older than this look (plan_frame.py)
            planned = targets_now(planned_on, observation, carried)
            grounding.planned_points = planned
            if self._target_grounding is None:
                self._target_grounding = Grounding(planned, self.task.scene, flat=self.estimate.layout())
        target_grounding, self._target_grounding = self._target_grounding or grounding, None
        arm_state = ArmState(
            positions={a: np.array(p, dtype=float) for a, p in self.scene.gripper_positions().items()},
            held=self._still_held,  # a snagged cycle's grippers did not let go
            over_bar=self._still_over_bar,  # ... and hold the garment over the bar, from that side
        )
        self._still_held, self._still_over_bar = {}, None
        targets: dict[str, np.ndarray] = {}
        opened: dict[str, np.ndarray] = {}  # held label -> where its gripper opened
        grasped_at: dict[str, np.ndarray] = {}  # grasped label -> where the grasp took hold
        for index, step in enumerate(steps):
            if self.on_step is not None:
                self.on_step(index, len(steps), step)
            use = grounding
            if self.library[step.primitive].effect == "acquire":
                carried.update(a.name for a in step.args if isinstance(a, KeypointArg))
                for arg in step.args:
                    if isinstance(arg, KeypointArg | BetweenArg | AcrossArg):
                        grasped_at[arg.label] = grounding.point(arg)
            if step.primitive == "moveto":
                use = target_grounding
                for label, arg in zip(list(arm_state.held.values()), step.args, strict=False):
                    if isinstance(arg, KeypointArg | BetweenArg | AcrossArg):
                        targets[label] = use.point(arg)
            held_before, over_bar_before = dict(arm_state.held), arm_state.over_bar
            context = ExpandContext(self.library[step.primitive], use, arm_state, self.task.family)
            phases = expand_step(step, context)
            for arm, label in held_before.items():
                if arm not in arm_state.held:
                    opened[label] = arm_state.positions[arm].copy()
            try:
                self.executor.play(phases)
            except Snagged:
                self._still_held, self._still_over_bar = held_before, over_bar_before
                raise
        # a fold's moves, for an observer that carries names through folds (observation.CarriedNames):
        # what each grasp held, where it took hold and the keypoint target it was carried to (where the
        # cloth lands; a fold lets go short of it, the cloth draping on), for every grasp; or none (the
        # cycle was no fold)
        moves = [
            (label, grasped_at[label], targets[label])
            for label in targets
            if label in opened and label in grasped_at
        ]
        report = getattr(self.observer, "after_cycle", None)
        if report is not None:
            report(moves if grasped_at and len(moves) == len(grasped_at) else [])
        return {label: (target, opened[label]) for label, target in targets.items() if label in opened}

    def _carried_since(self, planned_on: Observation) -> set[str]:
        """The keypoints grasped by the cycles played so far on the plan made on `planned_on`."""
        for observation, names in self._carried:
            if observation is planned_on:
                return names
        self._carried.append((planned_on, set()))
        return self._carried[-1][1]

    def _observe(self) -> Observation:
        with self.clock.stage("observe"):
            observation = self.observer.observe(self.scene)
        self.estimate.update(observation)
        return observation

    def _let_go(self) -> None:
        """After a missed grasp: open the hands and go home. Played through the executor, so that the
        record (what a robot is sent, the arms in the GIF) has the opening and the way home; nothing is
        held, so the simulator does not step the travel (Executor.motion), as it did not before."""
        from clasp_cli.primitives import HOME, GripperOp, Motion

        state, here = self.scene.gripper_state(), self.executor.positions()
        for arm in ("left", "right"):
            if state[arm].nodes:
                self.executor.gripper(GripperOp(arm, "open", here[arm]))
            else:
                self.scene.release(arm)
        way_home = {arm: np.vstack([here[arm], HOME[arm]]) for arm in ("left", "right")}
        self.executor.motion(Motion(way_home, label="back home after the missed grasp"))
        self.scene.set_gripper_positions({arm: p.copy() for arm, p in HOME.items()})  # exactly home

    # ----- corrections and replanning -------------------------------------------------------------
    def _correction(self, decision: Decision, targets, observation: Observation) -> list[Step]:
        """Pick the missed point up again where it now lies and carry it to its target.

        The point is the visible keypoint nearest to where its gripper let go; the target keeps the
        position grounded before the missed cycle (it lies under the moved cloth now)."""
        from clasp_cli.primitives import Grounding

        target, where = targets[decision.target]
        seen = [n for n in observation.visible() if n in observation.points] or list(observation.points)
        name = min(seen, key=lambda n: float(np.linalg.norm(observation.points[n][:2] - where[:2])))
        goal = "correction target"
        self._target_grounding = Grounding({goal: np.asarray(target, float)}, self.task.scene)
        return [
            Step(primitive="grasp", args=[KeypointArg(name=name)]),
            Step(primitive="moveto", args=[KeypointArg(name=goal)]),
            Step(primitive="release", args=[]),
        ]

    def _replan(self, observation: Observation, correct: bool = False) -> list[Step]:
        from clasp_cli.planning import PlanningError
        from clasp_cli.planning.base import ReplanRequest

        if self.planner is None:
            self.stop_reason = "no planner to ask for the rest of the task"
            return []
        request = ReplanRequest(
            self.spec.instruction, self.task.garment, self.task.family, observation, self.task.scene,
            history=self.records, flat=self.estimate.layout(), correct=correct,
        )  # fmt: skip
        with self.clock.stage("plan"):
            try:
                result = self.planner.replan(request)
            except PlanningError as exc:
                self.stop_reason = f"replanning failed: {exc.message}"
                return []
        plan = result.plan
        if not plan.steps:
            notes = result.record.notes
            self.stop_reason = notes[-1] if notes else "the planner has nothing more to do"
            return []
        context = CheckContext(scene=self.task.scene, keypoints=observation.keypoints)
        errors = [d for d in check_plan(plan, context) if d.is_error]
        if errors:
            self.stop_reason = f"the replanned cycle does not validate: {errors[0].message}"
            return []
        return plan.steps

    # ----- records --------------------------------------------------------------------------------
    def _record(self, kind, steps, measure: CycleMeasure | None, decision: Decision, started, sim_before,
                observation: Observation | None = None, error: str | None = None,
                belief: float | None = None) -> None:  # fmt: skip
        grasp = next((s for s in steps if s.primitive in ("grasp", "unfold")), None)
        record: dict[str, Any] = {
            "cycle": len(self.records) + 1,
            "kind": kind,
            "steps": "; ".join(step_text(s) for s in steps),
            "grasped": [a.label for a in grasp.args] if grasp else [],
            "measure": measure.to_dict() if measure else None,
            "decision": {"action": decision.action, "why": decision.why},
            "sim_steps": self.executor.sim_steps - sim_before,
            "wall_s": round(time.perf_counter() - started, 3),
        }
        if belief is not None:  # detected keypoints: how much the grasp was believed (note_progress)
            record["grasp_belief"] = round(belief, 4)
        if observation is not None:
            record["observed"] = {
                "visible": observation.visible(),
                "area_m2": round(observation.covered_area(), 5),
                "reference_area_m2": round(self.estimate.reference_area(), 5),
            }
            if self.estimate.silhouette_iou is not None:  # detected keypoints: the look's shape judged
                record["observed"]["silhouette_iou"] = self.estimate.silhouette_iou
            if observation.snapped:  # detected keypoints grounded on the nearest cloth (observation.py)
                record["observed"]["snapped_m"] = dict(observation.snapped)
        if error:
            record["error"] = error
        drapes = self.executor.drapes[self._drapes_seen :]
        self._drapes_seen = len(self.executor.drapes)
        if drapes:
            record["drape"] = drapes[-1]
        if self.spec.audit_coverage:  # analysis only: the loop never decides on these
            record["true_coverage"] = _true_coverage(self.scene)
            if observation is not None:
                record["observed"]["audit"] = keypoint_audit(self.scene, observation)
        self.records.append(record)
        if self.on_cycle is not None:
            self.on_cycle(record)

    def summary(self) -> dict[str, Any]:
        return {
            "mode": self.policy.mode,
            "cycles": self.state.cycles,
            "corrections": self.state.corrections,
            "retries": self.state.retries,
            "stopped": self.stop_reason,
            "policy": self.policy.model_dump(),
        }


def grasp_belief(steps: list[Step], planned_on: Observation) -> float | None:
    """The lower calibrated score of the keypoints a cycle grasped, on the look its plan was made on;
    None where they have no scores (exact keypoints) or the cycle grasped no named keypoint."""
    grasp = next((s for s in steps if s.primitive == "grasp"), None)
    keypoints = planned_on.keypoints.keypoints
    names = [a.label for a in grasp.args if a.label in keypoints] if grasp else []
    scores = [keypoints[n].score for n in names]
    if not names or any(score is None for score in scores):
        return None
    return min(float(score) for score in scores if score is not None)


def keypoint_audit(scene, observation: Observation) -> dict[str, dict]:
    """What the detector got wrong on one look, against the simulator's keypoints (0 error with the
    oracle): each seen keypoint's grounded table point (`seen_xy`) and score, every true keypoint
    (`true_xy`), and their same-name distance (`error_m`), all in metres; both point sets are kept so
    that an analysis can also ask whether an edge's two ends were only swapped (a mirrored garment)."""
    truth, kps = scene.keypoints_3d(), observation.keypoints.keypoints
    seen = [n for n in observation.visible() if n in observation.points]
    seen_xy = {n: np.asarray(observation.points[n], float)[:2] for n in seen}
    return {
        "error_m": {
            n: round(float(np.linalg.norm(seen_xy[n] - np.asarray(truth[n], float)[:2])), 4)
            for n in seen
            if n in truth
        },
        "seen_xy": {n: [round(float(c), 4) for c in xy] for n, xy in seen_xy.items()},
        "score": {n: kps[n].score for n in seen if kps[n].score is not None},
        "true_xy": {n: [round(float(c), 4) for c in np.asarray(p, float)[:2]] for n, p in truth.items()},
    }


def _true_coverage(scene) -> float:
    """The simulator's particle coverage (the success criterion's number), for auditing the estimate."""
    from clasp_cli.metrics.coverage import normalized_coverage, particle_radius_for

    flat = scene.garment.vertices.copy()
    flat[:, 2] = scene.rest_height
    return round(normalized_coverage(scene.node_positions(), flat, particle_radius_for(flat)), 4)
