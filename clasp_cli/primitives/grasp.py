"""grasp: approach above each contact point, descend, close, lift. Two points use both arms."""

from __future__ import annotations

import numpy as np

from clasp_cli.dsl.arms import assign_arms
from clasp_cli.dsl.models import Step
from clasp_cli.primitives.base import ExpandContext, GripperOp, Motion, Phase, PrimitiveError, lifted


def grasp_phases(ctx: ExpandContext, labels: list[str], points: list[np.ndarray]) -> list[Phase]:
    """Close free arms on `points` (world, m), holding each under its label: approach from above at a
    safe height, come straight down, close, lift. The arms are assigned so that they do not cross."""
    free = ctx.state.free_arms()
    if len(points) > len(free):
        raise PrimitiveError(f"{ctx.spec.name} needs {len(points)} free arm(s); {len(free)} free")
    arms = assign_arms(labels, free, [float(p[0]) for p in points])
    approach, depth = ctx.param("approach_height"), ctx.param("grasp_depth")
    contacts = {arm: lifted(p, max(float(p[2]), 0.0) + depth) for arm, p in zip(arms, points, strict=True)}
    down: dict[str, np.ndarray] = {}
    for arm, contact in contacts.items():
        start = ctx.state.positions[arm]
        above = lifted(contact, contact[2] + approach)
        # Travel at a safe height first, then come straight down onto the cloth.
        travel = lifted(start, max(start[2], above[2]))
        down[arm] = np.array([start, travel, above, contact])
    phases: list[Phase] = [Motion(down, "approach")]
    radius, stack = ctx.param("grasp_radius"), ctx.param("stack_radius")
    phases += [GripperOp(arm, "close", contacts[arm], radius, stack) for arm in arms]
    lift = ctx.param("lift_height")
    phases.append(Motion({arm: np.array([c, lifted(c, c[2] + lift)]) for arm, c in contacts.items()}, "lift"))
    for arm, contact, label in zip(arms, contacts.values(), labels, strict=True):
        ctx.state.positions[arm] = lifted(contact, contact[2] + lift)
        ctx.state.held[arm] = label
    return phases


def expand(step: Step, ctx: ExpandContext) -> list[Phase]:
    points = [ctx.grounding.point(a) for a in step.args]
    return grasp_phases(ctx, [a.label for a in step.args], points)
