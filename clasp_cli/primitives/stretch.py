"""stretch: lift the held edge until the garment hangs free, spread it to its flat length, hold still."""

from __future__ import annotations

import numpy as np

from clasp_cli.dsl.models import Step
from clasp_cli.primitives.base import ExpandContext, Motion, Phase, Settle, lifted
from clasp_cli.primitives.flat_edge import held_edge, table_centre


def lift_height(ctx: ExpandContext, hang: float) -> float:
    wanted = hang + ctx.param("lift_clearance")
    return float(np.clip(wanted, ctx.param("min_lift_height"), ctx.param("max_lift_height")))


def expand(step: Step, ctx: ExpandContext) -> list[Phase]:
    edge = held_edge(ctx)
    height = lift_height(ctx, edge.hang)
    left, right = edge.arms
    up = {
        arm: np.array([ctx.state.positions[arm], lifted(ctx.state.positions[arm], height)])
        for arm in edge.arms
    }
    # Hang the garment so that, laid back toward the robot (-y) by lay(), it ends centred on the table.
    centre = table_centre(ctx) + np.array([0.0, edge.hang / 2, 0.0])
    half = ctx.param("stretch_ratio") * edge.length / 2
    ends = {left: centre + [-half, 0.0, height - centre[2]], right: centre + [half, 0.0, height - centre[2]]}
    spread = {arm: np.array([up[arm][-1], ends[arm]]) for arm in edge.arms}
    for arm in edge.arms:
        ctx.state.positions[arm] = ends[arm]
    return [
        Motion(up, "lift free", ctx.param("speed")),
        Motion(spread, "spread", ctx.param("speed")),
        Settle(ctx.param("hold_time")),
    ]
