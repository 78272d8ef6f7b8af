"""Scoring a planner on hand-written instruction/plan pairs (tests/data/planner_cases*.yaml), for
benchmarks/planner_accuracy.py and planner_execution.py and for the tests (tests/test_planning_cases.py).

A case passes validation when the planner returns a plan that checks; it matches when the plan has the
expected steps, in order, modulo arm order (the points of a two-point grasp and its moveto may be listed
either way round, together) and modulo how a between(...) is written (between(a, b, t) is
between(b, a, 1 - t)), with fractions compared to 0.01. A refusal case passes when the planner refuses
(and, where the case says `refusal_mentions`, its message names that word: the action, garment or
requirement it cannot honour).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import yaml

from clasp_cli.dsl.diagnostics import DslError
from clasp_cli.dsl.keypoints import Keypoint, KeypointSet
from clasp_cli.dsl.models import AcrossArg, BetweenArg, KeypointArg, Plan, Step
from clasp_cli.dsl.plan_text import parse_plan_text
from clasp_cli.garments.ontology import DESCRIPTORS
from clasp_cli.planning.base import Planner, PlanningError
from clasp_cli.planning.embedded.layout import normalised_position


@dataclass
class Case:
    id: str
    category: str
    instruction: str
    expected: Plan | None  # None: the planner must refuse
    garment: str | None = None  # of the expected plan; the planner reads the garment from the instruction
    hidden: list[str] = field(default_factory=list)
    refusal_mentions: str | None = None  # a refusal must name this (what it cannot do, the garment...)

    def keypoints(self) -> KeypointSet | None:
        """A nominal detection in a 224 px image with the hidden keypoints covered, if any are hidden."""
        if not self.hidden:
            return None
        return nominal_keypoints(self.garment or "towel", self.hidden)


def nominal_keypoints(garment: str, hidden: list[str] | tuple[str, ...] = ()) -> KeypointSet:
    points = {}
    for name in DESCRIPTORS[garment]:
        x, y = normalised_position(garment, name)
        points[name] = Keypoint(u=20 + 184 * x, v=20 + 184 * y, visible=name not in hidden, score=0.9)
    return KeypointSet(garment=garment, image_size=(224, 224), keypoints=points)


def load_cases(path: str | Path) -> list[Case]:
    data = yaml.safe_load(Path(path).read_text())
    cases = []
    for item in data["cases"]:
        expected = None
        if item.get("expected") is not None:
            text = item["expected"]
            expected = parse_plan_text(text, f"{item['id']}.expected", item.get("garment"))
        cases.append(
            Case(
                id=item["id"],
                category=item["category"],
                instruction=item["instruction"],
                expected=expected,
                garment=item.get("garment"),
                hidden=list(item.get("hidden") or []),
                refusal_mentions=item.get("refusal_mentions"),
            )
        )
    return cases


def _arg_key(arg) -> tuple:
    if isinstance(arg, KeypointArg):
        return ("k", arg.name)
    if isinstance(arg, BetweenArg):
        start, end, t = arg.start, arg.end, arg.fraction
        if start > end:
            start, end, t = end, start, 1.0 - t
        return ("b", start, end, round(t, 2))
    if isinstance(arg, AcrossArg):  # the fold line's two points either way round
        return ("a", arg.point, *sorted((arg.start, arg.end)))
    return (arg.kind, getattr(arg, "name", getattr(arg, "value", None)))


def _steps_key(steps: list[Step]) -> list[tuple]:
    """Steps with two-point grasps (and their targets) put in a canonical order."""
    out: list[tuple] = []
    order: list[int] | None = None
    for step in steps:
        keys = [_arg_key(a) for a in step.args]
        if step.primitive == "grasp" and len(keys) == 2:
            order = [0, 1] if keys[0] <= keys[1] else [1, 0]
            keys = [keys[i] for i in order]
        elif step.primitive == "moveto" and order is not None and len(keys) == 2:
            keys = [keys[i] for i in order]
        elif step.primitive == "release":
            order = None
        out.append((step.primitive, tuple(keys)))
    return out


def same_steps(a: list[Step], b: list[Step]) -> bool:
    return _steps_key(a) == _steps_key(b)


@dataclass
class Outcome:
    case: Case
    valid: bool  # a checked plan came back (or, for a refusal case, the planner refused)
    match: bool  # the expected plan (or the expected refusal)
    plan: Plan | None = None
    error: str | None = None


def run_case(planner: Planner, case: Case) -> Outcome:
    try:
        result = planner.plan(case.instruction, keypoints=case.keypoints())
    except PlanningError as exc:
        refused = case.expected is None
        said = f"{exc.message} {exc.hint or ''}".lower()
        named = case.refusal_mentions is None or case.refusal_mentions.lower() in said
        return Outcome(case, refused, refused and named, None, exc.message)
    except DslError as exc:  # a planner bug, not a refusal: count it as a failure
        return Outcome(case, False, False, None, str(exc))
    if case.expected is None:
        return Outcome(case, False, False, result.plan, "planned an instruction that must be refused")
    valid = not any(d.is_error for d in result.diagnostics)
    return Outcome(case, valid, valid and same_steps(result.plan.steps, case.expected.steps), result.plan)


def summarise(outcomes: list[Outcome]) -> list[tuple[str, int, float, float]]:
    """(category, cases, fraction valid, fraction matching) per category, then 'all'."""
    categories = list(dict.fromkeys(o.case.category for o in outcomes))
    rows = []
    for category in [*categories, "all"]:
        chosen = [o for o in outcomes if category in ("all", o.case.category)]
        n = len(chosen)
        rows.append((category, n, sum(o.valid for o in chosen) / n, sum(o.match for o in chosen) / n))
    return rows
