"""lay: lower the stretched garment until it nearly touches, lay it back toward the robot, release low."""

from __future__ import annotations

import numpy as np

from clasp_cli.dsl.models import Step
from clasp_cli.primitives.base import ExpandContext, GripperOp, Motion, Phase, Settle, lifted
from clasp_cli.primitives.flat_edge import held_edge


def expand(step: Step, ctx: ExpandContext) -> list[Phase]:
    edge = held_edge(ctx)
    low = ctx.param("release_height")
    start = {arm: ctx.state.positions[arm].copy() for arm in edge.arms}
    top = min(float(p[2]) for p in start.values())
    touch = float(np.clip(edge.hang + ctx.param("touch_clearance"), low, top))
    back = (touch - low) * ctx.param("back_ratio")
    # First straight down until the lowest point nearly touches, then down and back together: the part
    # on the table stays put (friction) while the rest is laid out behind it, instead of heaping up.
    down = {arm: np.array([start[arm], lifted(start[arm], touch)]) for arm in edge.arms}
    ends = {arm: lifted(start[arm], low) - np.array([0.0, back, 0.0]) for arm in edge.arms}
    laying = {arm: np.array([down[arm][-1], ends[arm]]) for arm in edge.arms}
    phases: list[Phase] = [
        Motion(down, "lower", ctx.param("speed")),
        Motion(laying, "lay back", ctx.param("speed")),
        Settle(ctx.param("pause")),
    ]
    phases += [GripperOp(arm, "open", ends[arm].copy()) for arm in edge.arms]
    retreat = {
        arm: np.array([ends[arm], lifted(ends[arm], low + ctx.param("retreat_height"))]) for arm in edge.arms
    }
    phases += [Motion(retreat, "retreat"), Settle(ctx.param("settle_time"))]
    for arm in edge.arms:
        ctx.state.positions[arm] = retreat[arm][-1]
        del ctx.state.held[arm]
    return phases
