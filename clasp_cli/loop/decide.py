"""The loop's decision after each cycle: go on, correct, retry, replan or stop, under a LoopPolicy.

Every rule is bounded (the cycle budget, the no-progress patience, the correction and retry budgets),
so an episode always ends.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from clasp_cli.dsl.loop_policy import LoopPolicy
from clasp_cli.loop.measures import CycleMeasure

Action = Literal["go_on", "correct", "retry", "replan", "stop"]


@dataclass(frozen=True)
class Decision:
    action: Action
    why: str
    target: str | None = None  # correct: the held label whose target was missed


@dataclass
class LoopState:
    """What the loop has done so far (counts only; the cycle records live in the episode's result)."""

    cycles: int = 0
    corrections: int = 0
    retries: int = 0
    stalled: int = 0  # until_done: cycles in a row without progress
    doubted: int = 0  # until_done: cycles without progress not counted, their grasp doubted
    best_area: float = 0.0  # m^2, the largest garment footprint observed


def decide(
    policy: LoopPolicy,
    state: LoopState,
    measure: CycleMeasure | None,
    cycles_left: int,
    grasp_failed: bool = False,
    snagged: str = "",
) -> Decision:
    """The next action. `measure` is None when the cycle did not run to its end (`grasp_failed`, or
    `snagged`: why the garment held over the hanger bar was not let go)."""
    if snagged:
        if state.retries < policy.max_retries and state.cycles < policy.max_cycles:
            return Decision("retry", f"{snagged}: still held; carry it over the bar again")
        return Decision("stop", f"{snagged}; still held after {state.retries} retries, not let go")
    if state.cycles >= policy.max_cycles:
        return Decision("stop", f"cycle budget spent ({policy.max_cycles})")
    if grasp_failed:
        if state.retries < policy.max_retries:
            return Decision("retry", "the grasp found no cloth: observe again and repeat the cycle")
        return Decision("stop", f"the grasp found no cloth after {policy.max_retries} retries")
    assert measure is not None
    if policy.mode == "until_done":
        # Done when the estimate reaches the target, unless the look's silhouette says the garment does
        # not lie flat: with detected keypoints the estimate may still be the category's typical size,
        # and a garment larger than that reads as done while it is not (docs/perception.md).
        if measure.coverage >= policy.target_coverage and measure.looks_flat is not False:
            return Decision(
                "stop", f"estimated coverage {measure.coverage:.2f} reached {policy.target_coverage:.2f}"
            )
        if state.stalled >= policy.patience:
            stalled = f"no progress in {state.stalled} cycle(s) (gain < {policy.min_progress:.2f})"
            if state.corrections < policy.max_corrections:
                return Decision("correct", f"{stalled}: ask for a correction")
            return Decision("stop", stalled)
        if measure.coverage >= policy.target_coverage:
            why = f"estimated coverage {measure.coverage:.2f}, but the garment does not look flat"
            return Decision("replan", f"{why}: plan the next cycle")
        return Decision("replan", f"estimated coverage {measure.coverage:.2f}: plan the next cycle")
    miss = measure.worst_miss(policy.target_tolerance)
    if miss is not None and policy.correct_misses and state.corrections < policy.max_corrections:
        label, error = miss
        return Decision("correct", f'"{label}" ended {error * 100:.1f} cm from its target', target=label)
    missed = f'"{miss[0]}" ended {miss[1] * 100:.1f} cm from its target (not corrected)' if miss else ""
    if cycles_left == 0:
        return Decision("stop", "the plan is done" + (f"; {missed}" if missed else ""))
    if miss is not None:
        return Decision("go_on", missed)
    return Decision("go_on", "the cycle reached its targets" if measure.target_errors else "cycle done")


def note_progress(
    policy: LoopPolicy, state: LoopState, area: float, reference_area: float, belief: float | None = None
) -> None:
    """Update the no-progress count after a measured cycle: progress is a footprint larger than any
    before by at least min_progress of the estimated flat area. A cycle without it whose grasp was
    doubted (`belief`, the lower calibrated score of its grasped keypoints, under policy.doubt_below) is
    not counted: with the detector's names, two lay-outs in a row that do not gain say more about the
    names than about the garment (of the flattening failures at 9c44472, PyBullet seeds 1 and 2, 20 of
    24 stopped so with cycles left, most on grasps scored under 0.4; docs/bench.md)."""
    if area > state.best_area + policy.min_progress * reference_area:
        state.stalled = 0
    elif belief is not None and belief < policy.doubt_below:
        state.doubted += 1
    else:
        state.stalled += 1
    state.best_area = max(state.best_area, area)
