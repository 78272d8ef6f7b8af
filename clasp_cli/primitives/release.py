"""release: open one or both grippers, retreat upward and out to the arm's own side, let the cloth settle."""

from __future__ import annotations

import numpy as np

from clasp_cli.dsl.models import ArmArg, Step
from clasp_cli.primitives.base import (
    HOME,
    DrapeCheck,
    ExpandContext,
    GripperOp,
    Motion,
    Phase,
    Settle,
    lifted,
)


def expand(step: Step, ctx: ExpandContext) -> list[Phase]:
    named = [a.name for a in step.args if isinstance(a, ArmArg)]
    arms = [a for a in ctx.state.held_arms() if not named or a in named]
    phases: list[Phase] = []
    if ctx.state.over_bar is not None and arms:  # over the hanger: let go only if it is draped
        centre, far, radius = ctx.state.over_bar
        phases.append(
            DrapeCheck(centre, far, radius, ctx.param("drape_max_stretch"), ctx.param("drape_min_past_share"))
        )
        ctx.state.over_bar = None
    phases += [GripperOp(arm, "open", ctx.state.positions[arm].copy()) for arm in arms]
    retreat, park = ctx.param("retreat_height"), ctx.param("park_distance")
    moves = {}
    for arm in arms:
        start = ctx.state.positions[arm]
        up = lifted(start, start[2] + retreat)
        # Then out to the arm's own side, where its home is (left -x, right +x): a free hand left hovering
        # where it let go stood over the fold line the other hand carried the next edge to
        # (docs/robot.md). Free travel: the simulator does not step it while nothing is held.
        out = up + np.array([np.sign(HOME[arm][0]) * park, 0.0, 0.0])
        moves[arm] = np.array([start, up, out]) if park > 0 else np.array([start, up])
        ctx.state.positions[arm] = moves[arm][-1]
        del ctx.state.held[arm]
    if moves:
        phases.append(Motion(moves, "retreat"))
    phases.append(Settle(ctx.param("settle_time")))
    return phases
