"""Which arm takes which contact point: one rule, shared by the checker and the executor.

The robot faces the table from the image bottom, so its left arm works on the image's left (small u, -x).
Two points: the one further left goes to the left arm, so the arms never cross. One point: the only free
arm, or, with both free, the arm on the point's side. Without positions, the descriptor's words decide.
"""

from __future__ import annotations

from collections.abc import Sequence

# Plain data, no pydantic: the physics worker reads these too (sim/grippers.py, sim/rigid.py).
ARMS: tuple[str, ...] = ("left", "right")  # the order arms are named, driven and exported in
# Where the grippers start and return: off the cloth, toward the robot (-y), 30 cm up (metres, world frame).
HOME: dict[str, tuple[float, float, float]] = {"left": (-0.30, -0.60, 0.30), "right": (0.30, -0.60, 0.30)}
BOX_FLOOR_THICKNESS = 0.01  # m: a box's floor is a slab on the table; cloth in the box rests on it


def _side_from_name(name: str) -> str | None:
    words = name.split()
    if "left" in words and "right" not in words:
        return "left"
    if "right" in words and "left" not in words:
        return "right"
    return None


def assign_arms(
    names: Sequence[str],
    free_arms: Sequence[str],
    xs: Sequence[float | None] | None = None,
    centre_x: float = 0.0,
) -> list[str]:
    """Arms for the points `names` (optionally their x positions, or u pixels with centre_x the image centre).

    The caller guarantees len(names) <= len(free_arms).
    """
    xs = list(xs) if xs is not None else [None] * len(names)
    if len(names) == 2:
        if xs[0] is not None and xs[1] is not None and xs[0] != xs[1]:
            return ["left", "right"] if xs[0] < xs[1] else ["right", "left"]
        score = {"left": -1, None: 0, "right": 1}
        first, second = (score[_side_from_name(n)] for n in names)
        return ["right", "left"] if first > second else ["left", "right"]
    if len(names) == 1:
        if len(free_arms) == 1:
            return [free_arms[0]]
        side = ("left" if xs[0] < centre_x else "right") if xs[0] is not None else _side_from_name(names[0])
        return [side or "right"]
    return []
