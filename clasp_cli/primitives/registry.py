"""Primitive name -> implementation. A spec in primitives/ without an entry here validates but cannot run."""

from __future__ import annotations

from collections.abc import Callable

from clasp_cli.dsl.models import Step
from clasp_cli.primitives import (
    grasp,
    grasp_extremes,
    lay,
    moveto,
    press,
    pull,
    release,
    rotate,
    stretch,
    unfold,
)
from clasp_cli.primitives.base import ExpandContext, Phase, PrimitiveError

Expander = Callable[[Step, ExpandContext], list[Phase]]

IMPLEMENTATIONS: dict[str, Expander] = {
    "grasp": grasp.expand,
    "grasp_extremes": grasp_extremes.expand,
    "moveto": moveto.expand,
    "press": press.expand,
    "release": release.expand,
    "rotate": rotate.expand,
    "pull": pull.expand,
    "stretch": stretch.expand,
    "lay": lay.expand,
    "unfold": unfold.expand,
}


def expand_step(step: Step, ctx: ExpandContext) -> list[Phase]:
    """The phases of one validated step; updates ctx.state to where the arms end and what they hold."""
    implementation = IMPLEMENTATIONS.get(step.primitive)
    if implementation is None:
        raise PrimitiveError(
            f"primitive {step.primitive!r} has a spec but no implementation in clasp_cli.primitives; "
            "register one in clasp_cli/primitives/registry.py"
        )
    return implementation(step, ctx)
