"""A plan as cycles: each cycle runs from a grasp to the step that leaves both arms free again."""

from __future__ import annotations

from clasp_cli.dsl.models import Step
from clasp_cli.dsl.primitive_spec import PrimitiveLibrary


def split_cycles(steps: list[Step], library: PrimitiveLibrary) -> list[list[Step]]:
    """Consecutive groups of steps, each ending where nothing is held any more (or at the plan's end).

    Holding is tracked with the specs' `requires` and `effect` fields, so a new primitive is cut
    correctly without code here: a cycle ends at a step that lets go, or at a self-contained
    pick-and-place (needs free arms, keeps holding nothing). Steps before the first grasp belong to
    the first cycle.
    """
    cycles: list[list[Step]] = []
    current: list[Step] = []
    held = 0
    for step in steps:
        current.append(step)
        spec = library[step.primitive]
        if spec.effect == "acquire":
            held += spec.arms_used(len(step.args))
        elif spec.effect == "release":
            named = [a for a in step.args if getattr(a, "name", None) in ("left", "right")]
            held = max(0, held - len(named)) if named else 0
            if held == 0:
                cycles.append(current)
                current = []
        elif spec.requires == "free_arms" and held == 0:
            cycles.append(current)
            current = []
    if current:
        cycles.append(current)
    return cycles
