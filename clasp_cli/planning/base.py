"""The Planner interface and the record of what a planner did.

Every planner turns an instruction (plus garment, detected keypoints and the task library) into a Plan
that passes the checker, or raises PlanningError; never an unchecked plan. The record says how it got
there (the intent it read, examples retrieved, each model call and its reply, diagnostics, latency) so
that `clasp plan --json` and the benchmark can show it. Secrets (API keys) never enter a record.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any, Protocol, runtime_checkable

from clasp_cli.dsl.diagnostics import Diagnostic
from clasp_cli.dsl.keypoints import KeypointSet
from clasp_cli.dsl.models import Plan
from clasp_cli.dsl.scene import SceneSpec
from clasp_cli.dsl.task_library import TaskLibrary


@dataclass
class Attempt:
    """One model turn (LLM) or one composition (embedded): what came back and what the checker said."""

    kind: str  # "compose", "reasoning", "plan", "repair"
    reply: str | None = None
    diagnostics: list[dict[str, Any]] = field(default_factory=list)
    error: str | None = None
    latency_s: float = 0.0
    http: list[dict[str, Any]] = field(default_factory=list)  # each HTTP try: status, error, latency


@dataclass
class PlanRecord:
    planner: str
    instruction: str
    garment: str | None = None
    family: str | None = None
    task_id: str | None = None
    intent: dict[str, Any] | None = None
    retrieved: list[dict[str, Any]] = field(default_factory=list)  # [{"task": id, "score": s}]
    attempts: list[Attempt] = field(default_factory=list)
    messages: list[dict[str, Any]] = field(default_factory=list)  # the LLM conversation, in order
    reasoning: str | None = None
    notes: list[str] = field(default_factory=list)  # substitutions, approximations
    warnings: list[str] = field(default_factory=list)  # asked for and not done (e.g. a constraint)
    settings: dict[str, Any] = field(default_factory=dict)  # model, url, constrain (never the key)
    ok: bool = False
    error: str | None = None
    latency_s: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass
class PlanResult:
    plan: Plan
    record: PlanRecord
    diagnostics: list[Diagnostic] = field(default_factory=list)  # warnings of the final check
    # The embedded planner's geometry: (layout, [(fold line, contact points), ...]) in the layout's frame,
    # from which planning/derive.py makes a success criterion for an instruction without a task file.
    geometry: Any = None

    @property
    def family(self) -> str | None:
        return self.record.family

    @property
    def garment(self) -> str:
        return self.plan.garment

    @property
    def task_id(self) -> str | None:
        return self.record.task_id


class PlanningError(Exception):
    """The instruction could not be planned; nothing is to be executed."""

    def __init__(
        self,
        message: str,
        hint: str | None = None,
        diagnostics: list[Diagnostic] | None = None,
        record: PlanRecord | None = None,
    ):
        super().__init__(message)
        self.message = message
        self.hint = hint
        self.diagnostics = diagnostics or []
        self.record = record


@dataclass
class ReplanRequest:
    """The closed loop asks for the rest of a task: what it sees now and what has been done.

    `history` holds one record per executed cycle (its steps as text, the measure, the decision), as in
    result.json; `remaining` is what is left of the current plan (empty when the planner plans cycle by
    cycle). `observation` is a clasp_cli.observation.Observation (typed loosely: planning imports no
    perception).
    """

    instruction: str
    garment: str
    family: str
    observation: Any
    scene: SceneSpec | None = None
    history: list[dict[str, Any]] = field(default_factory=list)
    remaining: list[Any] = field(default_factory=list)  # Step
    flat: dict[str, Any] | None = None  # the loop's flat-layout estimate (descriptor -> x, y in m)
    correct: bool = False  # progress stalled: a correction is asked for (an empty plan: none to make)

    def progress_text(self) -> str:
        """The history and the observation, in words, for an LLM prompt."""
        lines = [f"Cycles done so far: {len(self.history)}"]
        for i, cycle in enumerate(self.history, 1):
            measure = cycle.get("measure") or {}
            lines.append(
                f"  cycle {i}: {cycle.get('steps', '')} -> estimated coverage "
                f"{measure.get('coverage', float('nan')):.2f}, change {measure.get('progress', 0.0):+.2f}; "
                f"{cycle.get('decision', {}).get('why', '')}"
            )
        kps = self.observation.keypoints
        seen = [f'"{n}" at ({kps.keypoints[n].u:.0f}, {kps.keypoints[n].v:.0f})' for n in kps.visible_names()]
        lines.append("Observed now (pixels): " + (", ".join(seen) or "no keypoint visible"))
        return "\n".join(lines)


@runtime_checkable
class Planner(Protocol):
    name: str

    def plan(
        self,
        instruction: str,
        garment: str | None = None,
        keypoints: KeypointSet | None = None,
        task_library: TaskLibrary | None = None,
        scene: SceneSpec | None = None,
    ) -> PlanResult:
        """A checked plan for the instruction, or PlanningError."""
        ...

    def replan(self, request: ReplanRequest) -> PlanResult:
        """A checked plan for the rest of the task from the current observation, or PlanningError."""
        ...
