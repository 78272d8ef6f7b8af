"""The hand-written benchmark cases: held apart from the task files, and the embedded planner's accuracy."""

from __future__ import annotations

from pathlib import Path

import pytest

from benchmarks.planner_cases import load_cases, run_case, same_steps, summarise
from clasp_cli.dsl.task_library import default_tasks
from clasp_cli.planning.embedded.planner import EmbeddedPlanner
from clasp_cli.planning.reading.intent import normalise

DATA = Path(__file__).parent / "data"
CASES = load_cases(DATA / "planner_cases.yaml")
BLIND = load_cases(DATA / "planner_cases_blind.yaml")


def test_at_least_100_cases_none_of_them_a_task_phrasing():
    assert len(CASES) >= 100
    phrasings = {normalise(p) for t in default_tasks() for p in t.task.instructions}
    assert not [c.id for c in CASES + BLIND if normalise(c.instruction) in phrasings]
    assert len({c.id for c in CASES + BLIND}) == len(CASES + BLIND)
    assert {"direction", "position", "times", "refuse", "keypoints"} <= {c.category for c in CASES}


def test_embedded_planner_accuracy():
    outcomes = [run_case(EmbeddedPlanner(), case) for case in CASES + BLIND]
    rows = {row[0]: row for row in summarise(outcomes)}
    _, n, valid, match = rows["all"]
    assert valid == 1.0, [o.case.id for o in outcomes if not o.valid]
    assert match >= 0.95, [o.case.id for o in outcomes if not o.match]


def test_matching_ignores_arm_order_and_between_orientation_only():
    case = next(c for c in CASES if c.id == "position-01")
    steps = [s.model_copy(deep=True) for s in case.expected.steps]
    grasp, moveto = steps[0], steps[1]
    grasp.args.reverse()
    moveto.args.reverse()
    for arg in moveto.args:
        arg.start, arg.end, arg.fraction = arg.end, arg.start, 1 - arg.fraction
    assert same_steps(steps, case.expected.steps)
    moveto.args.reverse()  # targets no longer follow their grasp points
    assert not same_steps(steps, case.expected.steps)


@pytest.mark.parametrize("case", [c for c in CASES if c.expected is None], ids=lambda c: c.id)
def test_refusal_cases_are_refused(case):
    outcome = run_case(EmbeddedPlanner(), case)
    assert outcome.match and outcome.plan is None and outcome.error


BLIND2_DEV = load_cases(DATA / "planner_cases_blind2_dev.yaml")
BLIND2_TEST = load_cases(DATA / "planner_cases_blind2_test.yaml")


def test_the_second_blind_batch_keeps_its_rule_cases_apart_from_its_measuring_cases():
    dev = {normalise(c.instruction) for c in BLIND2_DEV}
    test = {normalise(c.instruction) for c in BLIND2_TEST}
    assert not dev & test
    kinds = {"paraphrase", "typo", "synonym", "direction", "count", "position", "receptacle", "refusal"}
    assert {c.category for c in BLIND2_DEV} == kinds == {c.category for c in BLIND2_TEST}


@pytest.mark.parametrize(("cases", "bar"), [(BLIND2_DEV, 1.0), (BLIND2_TEST, 0.95)], ids=["dev", "test"])
def test_the_second_blind_batch_is_planned_or_refused_right(cases, bar):
    # dev drove the wording rules (all must pass); test was held out and scored once after (>= 95%)
    outcomes = [run_case(EmbeddedPlanner(), case) for case in cases]
    rows = {row[0]: row for row in summarise(outcomes)}
    assert rows["all"][3] >= bar, [o.case.id for o in outcomes if not o.match]
