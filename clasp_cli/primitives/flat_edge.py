"""Geometry shared by stretch and lay: the held edge of a garment being laid out flat.

Both primitives need two lengths of the garment as it lies flat: the held edge's length (how far apart to
hold the grippers) and how far the rest hangs below that edge (how high to lift, how far to move back
while laying down). They come from the grounding's flat-layout estimate (clasp_cli/loop/flat_estimate.py
builds it from what the camera has seen so far); without one, from the held points' current distance.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clasp_cli.primitives.base import ExpandContext, PrimitiveError

# Without a flat-layout estimate (the episode always gives one; a library caller may not): a pile's held
# points lie closer than flat, so the flat length is guessed at this multiple of their distance.
_PILE_GAP_TO_FLAT = 1.6


@dataclass(frozen=True)
class HeldEdge:
    arms: tuple[str, str]  # (arm that goes to -x, arm that goes to +x)
    length: float  # estimated flat length of the held edge, m
    hang: float  # estimated flat extent of the garment away from the edge, m


def held_edge(ctx: ExpandContext) -> HeldEdge:
    arms = ctx.state.held_arms()
    if len(arms) != 2:
        raise PrimitiveError("needs both arms holding the garment's edge")
    a, b = arms
    # The arm on the -x side keeps that side, so the arms never cross while spreading.
    if float(ctx.state.positions[a][0]) > float(ctx.state.positions[b][0]):
        a, b = b, a
    flat = ctx.grounding.flat
    la, lb = ctx.state.held[a], ctx.state.held[b]
    if flat is not None and la in flat and lb in flat:
        pa, pb = np.asarray(flat[la], float)[:2], np.asarray(flat[lb], float)[:2]
        length = float(np.linalg.norm(pb - pa))
        edge = (pb - pa) / max(length, 1e-9)
        normal = np.array([-edge[1], edge[0]])
        pts = np.array([np.asarray(p, float)[:2] for p in flat.values()])
        hang = float(np.max(np.abs((pts - pa) @ normal)))
    else:
        gap = ctx.state.positions[b] - ctx.state.positions[a]
        length = float(np.linalg.norm(gap[:2])) * _PILE_GAP_TO_FLAT
        hang = length
    if length < 0.05:
        raise PrimitiveError(
            f"the held points are {length * 100:.1f} cm apart on the flat garment: that is not an edge "
            "to lay out; grasp two corners of one edge"
        )
    return HeldEdge((a, b), length, hang)


def table_centre(ctx: ExpandContext) -> np.ndarray:
    """Where the laid-out garment should be centred: the table point under the camera (the origin)."""
    return np.zeros(3)
