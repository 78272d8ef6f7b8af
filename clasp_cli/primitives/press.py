"""press: push down along the table normal by the press depth, at given points or at the held points."""

from __future__ import annotations

import numpy as np

from clasp_cli.dsl.models import Step
from clasp_cli.primitives.base import ExpandContext, GripperOp, Motion, Phase, PrimitiveError, lifted


def expand(step: Step, ctx: ExpandContext) -> list[Phase]:
    depth = ctx.param("press_depth")
    if not step.args:  # press along the held edge: lower what is held by the press depth and back
        arms = ctx.state.held_arms()
        if not arms:
            raise PrimitiveError("press without points needs something held")
        down = {
            a: np.array(
                [ctx.state.positions[a], ctx.state.positions[a] - [0, 0, depth], ctx.state.positions[a]]
            )
            for a in arms
        }
        return [Motion(down, "press held edge")]
    free = ctx.state.free_arms()
    if not free:
        raise PrimitiveError("press at points needs a free arm")
    arm = free[-1]
    approach = ctx.param("approach_height")
    phases: list[Phase] = []
    for arg in step.args:
        point = ctx.grounding.point(arg)
        surface = lifted(point, max(float(point[2]), 0.0))
        start = ctx.state.positions[arm]
        above = lifted(surface, surface[2] + approach)
        phases.append(
            Motion(
                {arm: np.array([start, lifted(start, max(start[2], above[2])), above, surface])},
                "approach press",
            )
        )
        # Holding the cloth under the pad while pushing into the table is what flattens a bump there.
        phases.append(GripperOp(arm, "close", surface, 0.02))
        phases.append(Motion({arm: np.array([surface, surface - [0, 0, depth]])}, "press"))
        phases.append(GripperOp(arm, "open", surface - [0, 0, depth]))
        phases.append(Motion({arm: np.array([surface - [0, 0, depth], above])}, "lift"))
        ctx.state.positions[arm] = above
    return phases
