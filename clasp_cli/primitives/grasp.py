"""grasp: approach above each contact point, descend, close, lift. Two points use both arms."""

from __future__ import annotations

import numpy as np

from clasp_cli.dsl.arms import assign_arms
from clasp_cli.dsl.models import Step
from clasp_cli.primitives.base import ExpandContext, GripperOp, Motion, Phase, PrimitiveError, lifted

# The x order is kept unless it makes the arms travel this many times as far in all as the swap: a
# convention the simulator's records were made with is not overturned by a few centimetres either way.
SWAP_TRAVEL_RATIO = 1.5


def grasp_phases(ctx: ExpandContext, labels: list[str], points: list[np.ndarray]) -> list[Phase]:
    """Close free arms on `points` (world, m), holding each under its label: approach from above at a
    safe height, come straight down, close, lift. The arms are assigned so that they do not cross: in x
    order (clasp_cli/dsl/arms.py), swapped where the x order would cross their ways to the points or
    make them travel farther in all."""
    free = ctx.state.free_arms()
    if len(points) > len(free):
        raise PrimitiveError(f"{ctx.spec.name} needs {len(points)} free arm(s); {len(free)} free")
    arms = assign_arms(labels, free, [float(p[0]) for p in points])
    if len(arms) == 2:
        first, second = (ctx.state.positions[a][:2] for a in arms)
        if _paths_cross(first, second, points[0][:2], points[1][:2]) or _swap_travels_much_less(
            first, second, points[0][:2], points[1][:2]
        ):
            arms = arms[::-1]  # points one behind the other: the x order would cross or lengthen the ways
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


def _paths_cross(a0: np.ndarray, b0: np.ndarray, a1: np.ndarray, b1: np.ndarray) -> bool:
    """Whether the straight ways a0 -> a1 and b0 -> b1 (seen from above) cross each other. The arms
    take the points in x order, left arm to the left point, which keeps their ways apart unless the
    two points lie nearly one behind the other (a garment's shoulder and hem on one side): going in x
    order there, the two grippers pass through each other, which two real arms cannot."""

    def side(p: np.ndarray, q: np.ndarray, r: np.ndarray) -> float:
        return float((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]))

    return side(a0, a1, b0) * side(a0, a1, b1) < 0.0 and side(b0, b1, a0) * side(b0, b1, a1) < 0.0


def _swap_travels_much_less(a0: np.ndarray, b0: np.ndarray, a1: np.ndarray, b1: np.ndarray) -> bool:
    """Whether the grippers at a0 and b0, going to a1 and b1, travel (seen from above) more than
    SWAP_TRAVEL_RATIO times as far in all as going to b1 and a1. Where two points lie one behind the
    other their x order is a tie a millimetre decides: after the T-shirt's first third, the hands parked
    at either side (release), the x order sent the left arm 55 cm across to the far hem past the right
    arm, 2 cm from it (the arms' links 0.4 cm apart on two Pandas), against 28 cm to the shoulder."""
    kept = np.linalg.norm(a1 - a0) + np.linalg.norm(b1 - b0)
    swapped = np.linalg.norm(b1 - a0) + np.linalg.norm(a1 - b0)
    return bool(kept > SWAP_TRAVEL_RATIO * swapped)


def expand(step: Step, ctx: ExpandContext) -> list[Phase]:
    points = [ctx.grounding.point(a) for a in step.args]
    return grasp_phases(ctx, [a.label for a in step.args], points)
