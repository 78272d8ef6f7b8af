"""pull: move the two held points apart along their line by the stretch ratio of their distance."""

from __future__ import annotations

import numpy as np

from clasp_cli.dsl.models import Step
from clasp_cli.primitives.base import ExpandContext, Motion, Phase, PrimitiveError


def expand(step: Step, ctx: ExpandContext) -> list[Phase]:
    arms = ctx.state.held_arms()
    if len(arms) != 2:
        raise PrimitiveError("pull needs both arms holding")
    a, b = (ctx.state.positions[arm] for arm in arms)
    gap = (b - a) * np.array([1.0, 1.0, 0.0])
    # Each side moves half of the stretch, so the distance grows by stretch_ratio in all.
    shift = gap * ctx.param("stretch_ratio") / 2
    ends = {arms[0]: a - shift, arms[1]: b + shift}
    out = {arm: np.array([ctx.state.positions[arm], ends[arm]]) for arm in arms}
    for arm in arms:
        ctx.state.positions[arm] = ends[arm]
    return [Motion(out, "pull")]
