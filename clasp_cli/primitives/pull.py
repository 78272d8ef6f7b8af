"""pull: stretch the cloth between the two held points to flatten it.

The held points rise to the pull height (so the cloth hangs and untangles under its own weight), move
apart along their line by the stretch ratio of their distance, then sweep down to the table away from
the garment's centre, laying the stretched cloth out flat behind them.
"""

from __future__ import annotations

import numpy as np

from clasp_cli.dsl.models import Step
from clasp_cli.primitives.base import ExpandContext, Motion, Phase, PrimitiveError, lifted


def expand(step: Step, ctx: ExpandContext) -> list[Phase]:
    arms = ctx.state.held_arms()
    if len(arms) != 2:
        raise PrimitiveError("pull needs both arms holding")
    a, b = (ctx.state.positions[arm] for arm in arms)
    gap = (b - a) * np.array([1.0, 1.0, 0.0])
    # Each side moves half of the stretch, so the distance grows by stretch_ratio in all.
    shift = gap * ctx.param("stretch_ratio") / 2
    height = max(ctx.param("pull_height"), float(a[2]), float(b[2]))
    width = float(np.linalg.norm(gap))
    mid = (a + b) / 2
    points = np.array(list(ctx.grounding.points.values()), dtype=float)
    away = (mid - points.mean(axis=0)) * np.array([1.0, 1.0, 0.0]) if len(points) else np.zeros(3)
    normal = np.array([-gap[1], gap[0], 0.0]) / max(width, 1e-9)
    normal *= 1.0 if np.dot(normal, away) >= 0 else -1.0
    sweep = normal * ctx.param("lay_ratio") * width
    ends = {arms[0]: a - shift, arms[1]: b + shift}
    out = {}
    for arm, start in zip(arms, (a, b), strict=True):
        up = lifted(start, height)
        apart = lifted(ends[arm], height)
        down = lifted(ends[arm] + sweep, ctx.param("lay_height"))
        out[arm] = np.array([start, up, apart, down])
        ctx.state.positions[arm] = down
    return [Motion(out, "pull")]
