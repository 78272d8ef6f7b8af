"""The embedded planner: rules read the instruction, retrieval picks a seen example, geometry adapts it.

Offline and deterministic. It plans instructions it has never seen verbatim (paraphrases, other
directions, positions, numbers of folds, other garments) and refuses what it cannot read rather than
guessing. Every plan it returns has passed the checker against the keypoints and the scene.
"""

from __future__ import annotations

import time
from dataclasses import replace

from clasp_cli.dsl.checker import CheckContext, check_plan
from clasp_cli.dsl.diagnostics import has_errors
from clasp_cli.dsl.keypoints import KeypointSet
from clasp_cli.dsl.models import Plan, Step
from clasp_cli.dsl.scene import SceneSpec
from clasp_cli.dsl.task_library import TaskLibrary, default_tasks
from clasp_cli.garments.ontology import CATEGORIES
from clasp_cli.planning.base import Attempt, PlanningError, PlanRecord, PlanResult, ReplanRequest
from clasp_cli.planning.embedded.compose import (
    SEQUENCE_START,
    Composer,
    CompositionError,
    example_motion,
    fold_ops,
)
from clasp_cli.planning.embedded.layout import Layout
from clasp_cli.planning.embedded.retrieval import LexicalSimilarity, Retrieved, TextSimilarity, rank
from clasp_cli.planning.reading.intent import (
    Clause,
    FoldSpec,
    Intent,
    Motion,
    fold_spec,
    parse_instruction,
    strip_garment,
)
from clasp_cli.planning.reading.resolve import resolve_task


class EmbeddedPlanner:
    name = "embedded"

    def __init__(
        self,
        similarity: TextSimilarity | None = None,
        camera_width_m: float = 0.9,
        lenient: bool = False,
    ):
        self.similarity = similarity or LexicalSimilarity()
        self.camera_width_m = camera_width_m
        self.lenient = lenient  # words no rule reads are a warning, not a refusal

    def plan(
        self,
        instruction: str,
        garment: str | None = None,
        keypoints: KeypointSet | None = None,
        task_library: TaskLibrary | None = None,
        scene: SceneSpec | None = None,
    ) -> PlanResult:
        started = time.perf_counter()
        library = task_library or default_tasks()
        record = PlanRecord(planner=self.name, instruction=instruction)
        record.settings = {
            "similarity": self.similarity.name,
            "camera_width_m": self.camera_width_m,
            "lenient": self.lenient,
        }
        try:
            result = self._plan(instruction, garment, keypoints, library, scene, record)
        except PlanningError as exc:
            record.ok, record.error = False, exc.message
            record.latency_s = time.perf_counter() - started
            exc.record = record
            raise
        record.ok = True
        record.latency_s = time.perf_counter() - started
        return result

    def replan(self, request: ReplanRequest) -> PlanResult:
        """The rest of a task from the current observation (closed loop).

        Flattening: one more cycle, laying out the edge chosen from what is visible now
        (planning/embedded/flattening.py), avoiding edges whose cycle made no progress. Other families: the
        rest
        of the plan, unchanged; the episode grounds it on the new observation. (Fold geometry is derived
        on the flat garment, so re-deriving it from a half-folded garment's keypoints would be wrong.)
        """
        from clasp_cli.planning.embedded.flattening import correction_cycle, flatten_cycle

        started = time.perf_counter()
        record = PlanRecord(planner=self.name, instruction=request.instruction, garment=request.garment)
        record.family = request.family
        if request.family == "flatten":
            history = request.history
            stalled = [c for c in history if (c.get("measure") or {}).get("progress", 1.0) <= 0.0]
            try:
                if request.correct:
                    skip = tuple(c["grasped"][0] for c in stalled if len(c.get("grasped", [])) == 1)
                    steps, why = correction_cycle(request.observation, request.flat, skip)
                else:
                    avoid = tuple(tuple(c["grasped"]) for c in stalled if len(c.get("grasped", [])) == 2)
                    gains = [
                        c
                        for c in history
                        if len(c.get("grasped", [])) == 2 and (c.get("measure") or {}).get("progress", 0) > 0
                    ]
                    best = max(gains, key=lambda c: c["measure"]["progress"], default=None)
                    prefer = tuple(best["grasped"]) if best else None
                    steps, why = flatten_cycle(
                        request.garment, request.observation, avoid, prefer, request.flat
                    )
            except ValueError as exc:
                raise PlanningError(f"cannot plan the next flattening cycle: {exc}", record=record) from None
            record.notes.append(f"flattening cycle: {why}")
        else:
            steps = list(request.remaining)
            record.notes.append("the rest of the plan, grounded on the new observation")
        plan = Plan(garment=request.garment, instruction=request.instruction, steps=steps)
        if not steps:  # nothing (more) to do: an empty plan, which the loop reads as "stop"
            record.ok, record.latency_s = True, time.perf_counter() - started
            return PlanResult(plan, record, [])
        diagnostics = check_plan(
            plan, CheckContext(scene=request.scene, keypoints=request.observation.keypoints)
        )
        record.attempts.append(Attempt(kind="compose", diagnostics=[d.to_dict() for d in diagnostics]))
        record.latency_s = time.perf_counter() - started
        if has_errors(diagnostics):
            record.ok, record.error = False, diagnostics[0].message
            raise PlanningError(
                "the replanned steps do not pass the checks", "see the diagnostics", diagnostics, record
            )
        record.ok = True
        return PlanResult(plan, record, diagnostics)

    def _plan(self, instruction, garment, keypoints, library, scene, record: PlanRecord) -> PlanResult:
        if keypoints is not None and garment is not None and keypoints.garment != garment:
            raise PlanningError(f"--garment is {garment} but the keypoints are of a {keypoints.garment}")
        intent = parse_instruction(instruction, garment or (keypoints.garment if keypoints else None))
        record.intent = intent.to_dict()
        record.garment = intent.garment
        record.notes += [f"read {typed!r} as {known!r}" for typed, known in intent.corrections]
        if intent.problems:
            raise PlanningError(f"cannot plan {instruction!r}: {intent.problems[0]}", _HINT)
        if intent.garment is None:
            raise PlanningError(
                f"which garment? {instruction!r} names none{did_you_mean(intent.unread, 'garment')}",
                f"name it ({', '.join(CATEGORIES)}), or pass --garment / --keypoints",
            )
        if intent.unread:
            words = ", ".join(repr(w) for w in intent.unread)
            message = f"the planner does not read {words} in {instruction!r}"
            if not self.lenient:
                raise PlanningError(
                    f"cannot plan {instruction!r}: it does not read {words}{did_you_mean(intent.unread)}",
                    "rephrase without it (docs/planning.md lists the wording the rules read), "
                    "or pass --lenient to plan ignoring it",
                )
            record.warnings.append(f"{message}: planned ignoring it (--lenient)")
        if keypoints is not None and keypoints.garment != intent.garment:
            raise PlanningError(
                f"the instruction speaks of a {intent.garment} but the keypoints are of a {keypoints.garment}"
            )
        seen = library.seen()
        intent = self._settle_family(intent, seen, record)
        layout = (
            Layout.from_keypoints(keypoints, self.camera_width_m)
            if keypoints
            else Layout.nominal(intent.garment)
        )
        composer = Composer(layout)
        steps: list[Step] = []
        previous: Motion | None = None
        sequence = sum(1 for c in intent.clauses if c.fold is not None and c.fold.kind == "fold") > 1
        for clause in intent.clauses:
            candidates = rank(instruction, seen, clause.family, intent.garment, self.similarity)
            candidates = [c for c in candidates if c.loaded.task.family == clause.family]
            if not candidates:
                raise PlanningError(f"no seen task shows how to {clause.family} anything", _HINT)
            example = candidates[0]
            record.retrieved.append(example.to_dict())
            try:
                new_steps, previous = self._clause(clause, example, composer, previous, layout, sequence)
            except CompositionError as exc:
                raise PlanningError(f"cannot plan {instruction!r}: {exc.message}", exc.hint) from None
            steps += new_steps
        record.notes += composer.notes
        plan = Plan(garment=intent.garment, instruction=instruction, steps=steps)
        task = resolve_task(instruction, intent.garment, library)
        record.family = intent.family
        record.task_id = task.id if task else None
        context = CheckContext(scene=scene or (task.scene if task else None), keypoints=keypoints)
        diagnostics = check_plan(plan, context)
        record.attempts.append(Attempt(kind="compose", diagnostics=[d.to_dict() for d in diagnostics]))
        if has_errors(diagnostics):
            raise PlanningError(
                f"the plan for {instruction!r} does not pass the checks",
                "see the diagnostics",
                diagnostics,
            )
        if task is not None and len(steps) > task.max_steps:
            record.notes.append(f"{len(steps)} steps, over the task's budget of {task.max_steps}")
        return PlanResult(plan, record, diagnostics, geometry=(layout, list(composer.fold_lines)))

    def _settle_family(self, intent: Intent, seen, record: PlanRecord) -> Intent:
        """When no rule named the family, take the most similar seen task's, if it is similar enough."""
        if intent.clauses and all(c.family for c in intent.clauses):
            return intent
        ranked = rank(intent.instruction, seen, None, intent.garment, self.similarity)
        best = max(ranked, key=lambda r: r.score, default=None)
        if best is None or best.score < self.similarity.threshold:
            score = f" (closest: {best.phrasing!r}, similarity {best.score:.2f})" if best else ""
            raise PlanningError(
                f"cannot tell what {intent.instruction!r} asks for{score}"
                + did_you_mean(intent.unread, "verb"),
                "say fold, flatten, hang or place; e.g. 'fold the towel in half from left to right'",
            )
        record.notes.append(
            f"family {best.loaded.task.family!r} taken from the most similar seen task "
            f"{best.task_id} ({self.similarity.name} similarity {best.score:.2f})"
        )
        family = best.loaded.task.family
        clauses = [
            c if c.family else Clause(c.text, family, c.verb, c.receptacle, c.fold, c.hold)
            for c in intent.clauses
        ] or [Clause(intent.text, family)]
        if family == "fold":
            clauses = [
                c
                if c.fold
                else Clause(c.text, c.family, c.verb, c.receptacle, _fold_of(c.text, intent.garment), c.hold)
                for c in clauses
            ]
        return Intent(intent.instruction, intent.text, intent.garment, clauses, intent.problems)

    def _clause(
        self,
        clause: Clause,
        example: Retrieved,
        composer: Composer,
        previous: Motion | None,
        layout: Layout,
        sequence: bool,
    ) -> tuple[list[Step], Motion | None]:
        if clause.hold and clause.family not in ("hang", "place"):
            held = " and ".join(clause.hold)
            raise CompositionError(
                f"cannot choose where to hold the garment to {clause.family} it (asked: {held})",
                "a fold holds the edge its direction moves and flattening the corners it lays out; "
                "say the direction instead ('fold it from the collar down')",
            )
        if clause.family != "fold":
            steps = composer.transfer(example.loaded.example)
            return (_held_by(steps, clause.hold, layout) if clause.hold else steps), previous
        spec = clause.fold
        assert spec is not None  # fold clauses always carry a FoldSpec
        if spec.kind == "corner":
            a, b = spec.points  # type: ignore[misc]
            return composer.corner(a, b), previous
        if spec.kind == "sleeves":
            return composer.sleeves(spec.sides), previous
        learned = example_motion(example.loaded.example)
        default: Motion = learned[0] if learned else SEQUENCE_START
        if spec.motion is None and spec.axis is None:
            if previous is not None:
                spec = replace(spec, again=True)  # "..., then fold it (in half) again": alternate
            elif sequence:
                default = SEQUENCE_START  # the first fold of a sequence of clauses
        steps: list[Step] = []
        for op in fold_ops(spec, default, previous, layout):
            steps += composer.fold(op)
            previous = op.motion
        return steps, previous


def _held_by(steps: list[Step], hold: tuple[str, ...], layout: Layout) -> list[Step]:
    """The example's hang/place steps holding the garment by the named keypoints instead."""
    from clasp_cli.dsl.models import KeypointArg

    hidden = [name for name in hold if name not in layout.usable]
    if hidden:
        raise CompositionError(
            f"cannot hold the garment by {' and '.join(hold)}: {', '.join(hidden)} is not visible",
            "hold it by a visible part, or let the planner choose",
        )
    out: list[Step] = []
    for step in steps:
        if step.primitive == "grasp":
            step = step.model_copy(update={"args": [KeypointArg(name=n) for n in hold]})
        out.append(step)
    return out


def did_you_mean(words: list[str], kind: str = "any") -> str:
    """' (did you mean "towel"?)' for unread words close to a garment or verb word, else ''."""
    import difflib

    from clasp_cli.garments.ontology import GARMENT_ALIASES
    from clasp_cli.planning.reading import lexicon as lx

    pools = {
        "garment": [g for g in GARMENT_ALIASES if " " not in g],
        "verb": [v for verbs in lx.FAMILY_VERBS.values() for v in verbs if " " not in v],
    }
    pool = pools.get(kind) or pools["garment"] + pools["verb"]
    guesses = []
    for word in words:
        close = difflib.get_close_matches(word, pool, n=1, cutoff=0.7)
        if close:
            guesses.append(f"{close[0]!r} for {word!r}")
    return f" (did you mean {', '.join(guesses)}?)" if guesses else ""


def _fold_of(text: str, garment: str | None) -> FoldSpec:
    problems: list[str] = []
    spec = fold_spec(strip_garment(text), garment, problems)
    return spec if not problems else FoldSpec()


_HINT = (
    "the embedded planner folds (direction, position, times), flattens, hangs and places; "
    "see docs/planning.md"
)
