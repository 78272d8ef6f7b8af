"""How the closed loop runs a task: data, with one default per task family, overridable in a task file.

The loop (clasp_cli/loop/) observes after every grasp ... release cycle, measures what the cycle did from
the observation alone, and decides: go on, correct, retry, replan or stop. These fields are its knobs;
docs/loop.md explains each measure and how the defaults were chosen.
"""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field


class LoopPolicy(BaseModel):
    # defer_build: the validator is built on first validation, not on import (issue 19).
    model_config = ConfigDict(extra="forbid", defer_build=True)

    mode: Literal["follow", "until_done"] = Field(
        "follow",
        description="follow: execute the plan's cycles in order, measuring each (folds, hanging, placing). "
        "until_done: ask the planner for one cycle at a time from the current observation until the goal "
        "measure is met (flattening).",
    )
    max_cycles: int = Field(8, ge=1, le=100, description="Most grasp ... release cycles in an episode.")
    target_coverage: float = Field(
        0.93, gt=0, le=1.5, description="until_done: stop once the estimated coverage reaches this."
    )
    min_progress: float = Field(
        0.01, ge=0, description="until_done: an estimated-coverage gain below this is no progress."
    )
    patience: int = Field(
        2, ge=1, description="until_done: cycles in a row without progress before stopping."
    )
    doubt_below: float = Field(
        0.0,
        ge=0,
        le=1,
        description="until_done: a cycle without progress whose grasp was doubted (the lower of its grasped "
        "keypoints' calibrated scores under this) does not count toward patience: the names, not the "
        "garment, may be why it did not gain. The cycle budget still bounds the episode. 0: every cycle "
        "counts; exact keypoints (no scores) always count.",
    )
    target_tolerance: float = Field(
        0.04, gt=0, description="follow: a moved point within this (m) of its target has reached it."
    )
    correct_misses: bool = Field(
        False, description="follow: a cycle that misses a target is followed by a pick-and-place correction."
    )
    max_corrections: int = Field(
        2,
        ge=0,
        description="Corrections allowed in an episode (follow: of missed targets; until_done: cycles the "
        "planner is asked for once progress stalls, e.g. unfolding a folded-over sleeve).",
    )
    max_retries: int = Field(
        1,
        ge=0,
        description="Repeats of a cycle whose grasp found no cloth, or of the carry over the hanger bar when "
        "the garment was found snagged on it (not let go).",
    )


# Fold, hang and place follow their plans and measure; corrections stay off there until measured not to
# lower those families' rates (docs/bench.md). Flattening replans every cycle from what it sees.
FAMILY_DEFAULTS: dict[str, dict] = {
    # patience 2: one lay-out that does not gain gets one more try. Measured on 10 trials per garment
    # (docs/bench.md, "Flattening: patience"): MuJoCo 32 -> 34 of 40 (bench seed 0) and 28 -> 32 (seed 1),
    # PyBullet 18 -> 17 (seed 0, its misses are mostly the stability guard). Patience 1 had been chosen on
    # PyBullet, where every extra cycle risked the cloth (in 54 cycles run after one that had reached 0.93
    # true coverage, 28 lowered it). No corrections by default: 1 of 5 unfold() corrections gained
    # coverage (docs/bench.md); a task file may turn them on with `loop: {max_corrections: 2}`.
    # doubt_below 0.4: see note_progress (clasp_cli/loop/decide.py).
    "flatten": {
        "mode": "until_done",
        "max_cycles": 8,
        "patience": 2,
        "max_corrections": 0,
        "doubt_below": 0.4,
    },  # fmt: skip
    "fold": {"mode": "follow"},
    "hang": {"mode": "follow"},
    "place": {"mode": "follow"},
}


def policy_for(family: str, override: LoopPolicy | None = None, **changes) -> LoopPolicy:
    """The family's default policy, with a task file's `loop:` fields and then `changes` on top."""
    fields = dict(FAMILY_DEFAULTS.get(family, {}))
    if override is not None:
        fields.update(override.model_dump(exclude_unset=True))
    fields.update({k: v for k, v in changes.items() if v is not None})
    return LoopPolicy(**fields)
