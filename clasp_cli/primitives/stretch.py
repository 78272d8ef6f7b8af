"""stretch: lift the held edge until the garment hangs free, spread it to its flat length, hold still."""

from __future__ import annotations

import numpy as np

from clasp_cli.dsl.models import Step
from clasp_cli.primitives.base import ExpandContext, Motion, Phase, Settle, lifted
from clasp_cli.primitives.flat_edge import held_edge, table_centre


def lift_height(ctx: ExpandContext, hang: float) -> float:
    wanted = ctx.param("hang_stretch") * hang + ctx.param("lift_clearance")
    return float(np.clip(wanted, ctx.param("min_lift_height"), ctx.param("max_lift_height")))


def expand(step: Step, ctx: ExpandContext) -> list[Phase]:
    edge = held_edge(ctx)
    height = lift_height(ctx, edge.hang)
    left, right = edge.arms
    speed = ctx.param("speed")
    up = {
        arm: np.array([ctx.state.positions[arm], lifted(ctx.state.positions[arm], height)])
        for arm in edge.arms
    }
    centre = lifted(table_centre(ctx), height)
    half = ctx.param("stretch_ratio") * edge.length / 2
    ends = {left: centre + [-half, 0.0, 0.0], right: centre + [half, 0.0, 0.0]}
    spread = {arm: np.array([up[arm][-1], ends[arm]]) for arm in edge.arms}
    for arm in edge.arms:
        ctx.state.positions[arm] = ends[arm]
    return [Motion(up, "lift free", speed), Motion(spread, "spread", speed), Settle(ctx.param("hold_time"))]
