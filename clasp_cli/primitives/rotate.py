"""rotate: turn the held points about the vertical axis through their centre (counter-clockwise > 0)."""

from __future__ import annotations

import numpy as np

from clasp_cli.dsl.models import NumberArg, Step
from clasp_cli.primitives.base import ExpandContext, Motion, Phase, PrimitiveError


def expand(step: Step, ctx: ExpandContext) -> list[Phase]:
    arms = ctx.state.held_arms()
    if not arms:
        raise PrimitiveError("rotate while nothing is held")
    degrees = step.args[0]
    if not isinstance(degrees, NumberArg):  # the checker admits only a number (primitives/rotate.yaml)
        raise PrimitiveError(f"rotate takes an angle in degrees, not {degrees.label!r}")
    angle = np.radians(degrees.value)
    count = max(2, int(np.ceil(abs(np.degrees(angle)) / ctx.param("max_step_deg"))) + 1)
    centre = np.mean([ctx.state.positions[a] for a in arms], axis=0)
    out = {}
    for arm in arms:
        rel = ctx.state.positions[arm] - centre
        points = []
        for theta in np.linspace(0.0, angle, count):
            c, s = np.cos(theta), np.sin(theta)
            points.append(centre + np.array([c * rel[0] - s * rel[1], s * rel[0] + c * rel[1], rel[2]]))
        out[arm] = np.array(points)
        ctx.state.positions[arm] = out[arm][-1]
    return [Motion(out, f"rotate {degrees.value:g} deg")]
