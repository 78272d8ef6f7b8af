"""moveto: carry the held points to their targets (keypoints, between points, or a receptacle)."""

from __future__ import annotations

import numpy as np

from clasp_cli.dsl.models import ReceptacleArg, Step
from clasp_cli.primitives.base import ExpandContext, Motion, Phase, PrimitiveError, arc, lifted


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-9 else np.zeros_like(v)


def _turned_offsets(starts: np.ndarray, axis: np.ndarray) -> list[np.ndarray]:
    """Each gripper's offset from the held edge's middle once the edge is turned along `axis`, at the
    edge's full length (a projection onto the axis shortened the edge of a garment grasped at an angle,
    down to nothing at right angles); each arm keeps its side of the middle, the first one the negative
    side when the edge stands at right angles to the axis."""
    mid = starts.mean(axis=0)
    offsets = []
    for k, start in enumerate(starts):
        half = float(np.linalg.norm((start - mid)[:2]))
        along = float(np.dot(start - mid, axis))
        sign = np.sign(along) if abs(along) > 1e-9 else (-1.0 if k == 0 else 1.0)
        offsets.append(axis * sign * half)
    return offsets


def _to_points(step: Step, ctx: ExpandContext, arms: list[str]) -> dict[str, np.ndarray]:
    """A fold: each held edge point travels on an arc and is laid just above its target."""
    place = ctx.param("place_height")
    out: dict[str, np.ndarray] = {}
    for arm, arg in zip(arms, step.args, strict=True):
        start = ctx.state.positions[arm]
        target = ctx.grounding.point(arg)
        end = lifted(target, max(float(target[2]), 0.0) + place)
        travel = float(np.linalg.norm((end - start)[:2]))
        peak = max(ctx.param("arc_height"), ctx.param("arc_height_ratio") * travel)
        out[arm] = arc(start, end, peak - max(0.0, float(start[2] - end[2])) / 2)
        ctx.state.positions[arm] = end
    return out


def _to_hanger(ctx: ExpandContext, arms: list[str]) -> dict[str, np.ndarray]:
    """Over the bar and down its far side, so that the garment balances across the bar."""
    hanger = ctx.grounding.scene.hanger
    if hanger is None:
        raise PrimitiveError("the scene has no hanger")
    centre = np.array(hanger.position, dtype=float)
    yaw = np.radians(hanger.yaw_deg)
    along = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    starts = np.array([ctx.state.positions[a] for a in arms])
    mid = starts.mean(axis=0)
    foot = centre + along * float(np.dot(mid - centre, along))
    if ctx.state.over_bar is not None:
        # Already over the bar (the garment snagged and was not let go): back over to the near side and
        # across again the same way, not down the far side's other face
        across = np.asarray(ctx.state.over_bar[1], dtype=float)
    else:
        across = _unit((foot - mid) * np.array([1.0, 1.0, 0.0]))
        across -= along * float(np.dot(across, along))
        across = _unit(across) if np.linalg.norm(across) > 1e-9 else np.array([-along[1], along[0], 0.0])
    bar_top = centre[2] + hanger.radius
    # Lay half of the garment's length (measured across the bar, as it will hang) over the far side, so
    # that it balances; never lower than the table allows.
    points = np.array(list(ctx.grounding.points.values()), dtype=float)
    # (its extent away from the held edge, which is carried along the bar: the grasped edge is one end of
    # it, wherever the grippers are now and however the garment is turned on the table)
    edge = (starts[-1] - starts[0]) * np.array([1.0, 1.0, 0.0])
    away = _unit(np.array([-edge[1], edge[0], 0.0])) if np.linalg.norm(edge) > 1e-6 else across
    length = float(np.ptp(points @ away)) if len(points) else 0.3
    drop = min(length / 2 * ctx.param("hang_stretch"), bar_top - 0.05)
    # Cross so high that the bar meets the hanging garment below its middle: the grippers then go down
    # the far side and the cloth drapes over the bar by itself. Crossing lower, the bar caught the cloth
    # 8 cm under the grippers and 20-28 cm of it had to be dragged over the bar as they went down: the
    # held edge stretched 6-7x and snapped off on release. Never so low that cloth still lies on the
    # table (it would be dragged along and hang on the near side only).
    hanging = length * ctx.param("hang_stretch")
    above = min(
        max(bar_top + hanging / 2 + ctx.param("hang_cross_margin"), hanging + 0.05, bar_top + 0.08),
        ctx.param("max_carry_height"),
    )
    # A long garment cannot cross that high (the arms' reach): the bar meets it above its middle and
    # most of it stays on the near side. Carrying the held points further beyond the bar, in proportion
    # to the length, pulls more of it over.
    beyond = max(ctx.param("hang_clearance"), ctx.param("hang_clearance_ratio") * hanging)
    out: dict[str, np.ndarray] = {}
    for arm, start, offset in zip(arms, starts, _turned_offsets(starts, along), strict=True):
        near = lifted(foot + offset - across * 0.10, above)
        over = lifted(foot + offset + across * beyond, above)
        down = lifted(over, bar_top - drop)
        out[arm] = np.array([start, lifted(start, above), near, over, down])
        ctx.state.positions[arm] = down
    ctx.state.over_bar = (centre, across, float(hanger.radius))
    return out


def _to_box(ctx: ExpandContext, arms: list[str]) -> dict[str, np.ndarray]:
    """Lift so the garment hangs free from the held edge, carry it over the box, then lower it while
    moving across the box at right angles to the held edge: the garment lies down flat along the
    floor from its hanging end, centred in the box."""
    box = ctx.grounding.scene.box
    if box is None:
        raise PrimitiveError("the scene has no box")
    centre = np.array([box.position[0], box.position[1], 0.0])
    starts = np.array([ctx.state.positions[a] for a in arms])
    mid = starts.mean(axis=0)
    toward = _unit((centre - mid) * np.array([1.0, 1.0, 0.0]))
    if len(arms) == 2 and np.linalg.norm((starts[1] - starts[0])[:2]) > 1e-6:
        edge = _unit((starts[1] - starts[0]) * np.array([1.0, 1.0, 0.0]))
        direction = np.array([-edge[1], edge[0], 0.0])
        direction *= 1.0 if np.dot(direction, toward) >= 0 else -1.0
    else:
        direction = toward
    yaw = np.radians(box.yaw_deg)
    box_x, box_y = np.array([np.cos(yaw), np.sin(yaw), 0.0]), np.array([-np.sin(yaw), np.cos(yaw), 0.0])
    # Lay the garment along the box's axis nearest its own: the held edge is turned while carried, so a
    # garment grasped at an angle (a turned start) is not laid across the box's corner and over a wall
    # (measured on rotated trousers: 5-23% of the particles outside the box).
    direction = max((box_x, -box_x, box_y, -box_y), key=lambda axis: float(np.dot(axis, direction)))
    half_depth = 0.5 * (
        abs(float(np.dot(direction, box_x))) * box.inner_size[0]
        + abs(float(np.dot(direction, box_y))) * box.inner_size[1]
    )
    # How far the garment hangs below the held edge: its extent at right angles to the edge.
    points = np.array(list(ctx.grounding.points.values()), dtype=float)
    hang = float(np.max(np.abs((points - mid) @ direction))) if len(points) else 0.3
    scene = ctx.grounding.scene
    floor = scene.floor_z() if scene is not None else 0.0  # the surface the garment lies on in the box
    # The hanging end trails the carry and lands nearer the near wall than the grippers: it gets the
    # wider margin. A garment longer than the floor between the margins is laid with its held edge short
    # of the far wall (the rest bunches behind it).
    near, far = ctx.param("box_near_margin"), ctx.param("box_far_margin")
    lay = min(hang, 2 * half_depth - near - far)
    entry = centre - direction * min(lay / 2, half_depth - near)  # centred in the box where it fits
    hanging = hang * ctx.param("hang_stretch")  # a garment held by one edge stretches under its weight
    # its free end clears the walls while carried, as high as the arms reach
    reach = ctx.param("max_carry_height")
    top = min(hanging + floor + box.wall_height + ctx.param("box_wall_clearance"), reach)
    touch = min(floor + hanging + 0.01, reach)  # the hanging end just above the floor, inside the near wall
    side = np.cross(np.array([0.0, 0.0, 1.0]), direction)
    out: dict[str, np.ndarray] = {}
    for arm, start, offset in zip(arms, starts, _turned_offsets(starts, side), strict=True):
        over = lifted(entry + offset, max(top, touch))
        down = lifted(over, touch)
        rest = lifted(entry + offset + direction * lay, floor + ctx.param("box_drop_height"))
        out[arm] = np.array([start, lifted(start, max(top, touch)), over, down, rest])
        ctx.state.positions[arm] = rest
    return out


def expand(step: Step, ctx: ExpandContext) -> list[Phase]:
    arms = ctx.state.held_arms()
    if not arms:
        raise PrimitiveError("moveto while nothing is held")
    if len(step.args) == 1 and isinstance(step.args[0], ReceptacleArg):
        name = step.args[0].name
        waypoints = _to_hanger(ctx, arms) if name == "hanger" else _to_box(ctx, arms)
        return [Motion(waypoints, f"to {name}")]
    if len(step.args) != len(arms):
        raise PrimitiveError(f"moveto has {len(step.args)} targets for {len(arms)} held points")
    return [Motion(_to_points(step, ctx, arms), "carry")]
