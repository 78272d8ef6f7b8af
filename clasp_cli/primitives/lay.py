"""lay: lower the stretched garment until it nearly touches, lay it back toward the robot, drag, release."""

from __future__ import annotations

import numpy as np

from clasp_cli.dsl.models import Step
from clasp_cli.primitives.base import ExpandContext, GripperOp, Motion, Phase, Settle, lifted
from clasp_cli.primitives.flat_edge import held_edge, table_centre

BACK = np.array([0.0, -1.0, 0.0])  # toward the robot, which stands at the image bottom (-y)


def expand(step: Step, ctx: ExpandContext) -> list[Phase]:
    edge = held_edge(ctx)
    low = ctx.param("release_height")
    start = {arm: ctx.state.positions[arm].copy() for arm in edge.arms}
    top = min(float(p[2]) for p in start.values())
    hanging = ctx.param("hang_stretch") * edge.hang
    touch = float(np.clip(hanging + ctx.param("touch_clearance"), low, top))  # lowest point just clear
    back = (touch - low) * ctx.param("back_ratio")
    drag = ctx.param("drag_distance")
    # Where lowering starts: the hanging end touches the table first and friction keeps it there while
    # the rest is laid back over `back` and the edge dragged (measured: a trousers' legs stayed where they
    # touched, the drag stretched the cloth, which sprang back on release). So the touch point goes half
    # the laid length beyond the table's centre, and the garment ends centred in the camera's view. (It
    # went back + drag - hang/2 beyond, on the assumption that the drag carries the whole garment: laid
    # trousers then lay 30-38% outside the image, and the coverage estimate read 0.62 at a true 0.95.)
    centre = table_centre(ctx)
    shift = centre - BACK * (back / 2)
    speed = ctx.param("speed")
    over = {arm: np.array([start[arm], start[arm] + (shift - centre) * [0.0, 1.0, 0.0]]) for arm in edge.arms}
    down = {arm: np.array([over[arm][-1], lifted(over[arm][-1], touch)]) for arm in edge.arms}
    laid = {arm: lifted(down[arm][-1], low) + BACK * back for arm in edge.arms}
    dragged = {arm: laid[arm] + BACK * drag for arm in edge.arms}
    phases: list[Phase] = [
        Motion(over, "over the lay-out start", speed),
        Motion(down, "lower", speed),
        # Lowering and moving back together: the part on the table stays put (friction) while the rest
        # is laid out behind it, instead of heaping up.
        Motion({arm: np.array([down[arm][-1], laid[arm]]) for arm in edge.arms}, "lay back", speed),
        # Dragging the laid edge back pulls the wrinkles and folded-under parts smooth.
        Motion(
            {arm: np.array([laid[arm], dragged[arm]]) for arm in edge.arms}, "drag", ctx.param("drag_speed")
        ),
        Settle(ctx.param("pause")),
    ]
    phases += [GripperOp(arm, "open", dragged[arm].copy()) for arm in edge.arms]
    retreat = {
        arm: np.array([dragged[arm], lifted(dragged[arm], low + ctx.param("retreat_height"))])
        for arm in edge.arms
    }
    phases += [Motion(retreat, "retreat"), Settle(ctx.param("settle_time"))]
    for arm in edge.arms:
        ctx.state.positions[arm] = retreat[arm][-1]
        del ctx.state.held[arm]
    return phases
