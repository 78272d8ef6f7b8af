"""unfold: pick one keypoint and lay it where the flat garment would have it (flat_target.py)."""

from __future__ import annotations

import numpy as np

from clasp_cli.dsl.arms import assign_arms
from clasp_cli.dsl.models import Step
from clasp_cli.primitives.base import (
    ExpandContext,
    GripperOp,
    Motion,
    Phase,
    PrimitiveError,
    Settle,
    arc,
    lifted,
)
from clasp_cli.primitives.flat_target import flat_position


def expand(step: Step, ctx: ExpandContext) -> list[Phase]:
    free = ctx.state.free_arms()
    if not free or ctx.state.held:
        raise PrimitiveError("unfold needs a free hand and nothing held")
    label = step.args[0].label
    point = ctx.grounding.point(step.args[0])
    target, _ = flat_position(ctx.grounding, label)
    arm = assign_arms([label], free, [float(point[0])])[0]
    contact = lifted(point, max(float(point[2]), 0.0) + 0.002)
    start = ctx.state.positions[arm]
    lift = ctx.param("lift_height")
    above = lifted(contact, contact[2] + lift)
    down = Motion(
        {arm: np.array([start, lifted(start, max(start[2], above[2])), above, contact])}, "approach"
    )
    up = lifted(contact, contact[2] + lift)
    place = lifted(target, ctx.param("place_height"))
    carry = arc(up, place, ctx.param("arc_height"))
    retreat = lifted(place, place[2] + lift)
    ctx.state.positions[arm] = retreat
    return [
        down,
        GripperOp(arm, "close", contact, ctx.param("grasp_radius")),
        Motion({arm: np.array([contact, up])}, "lift"),
        Motion({arm: carry}, "carry"),
        GripperOp(arm, "open", place.copy()),
        Motion({arm: np.array([place, retreat])}, "retreat"),
        Settle(ctx.param("settle_time")),
    ]
