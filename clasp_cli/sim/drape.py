"""How a garment held over the hanger bar lies, just before the grippers let go: the drape sensor.

Two numbers decide whether letting go hangs the garment or loses it (measured on bench trials, issue 12):

- **stretch**: the largest ratio of current to rest length among the mesh edges around the held nodes.
  A garment that slides over the bar as the grippers go down stays near its rest length (1.3-2.9x at the
  worst edge); one that snags on the bar is dragged out along the held edge (6.3-6.9x), and snaps off the
  bar when released.
- **past share**: the share of the garment's nodes beyond the bar, on the side the grippers went down.
  A garment that hangs stays balanced across the bar (59-172 nodes past it); one with 22-37 past slides
  back off on the near side.

A real robot reads the same two facts from its wrist force sensors (a snag is a pull far above the
garment's weight) and a camera; in the simulator they come from the cloth's nodes. The loop never reads
nodes: it receives the verdict, as it would from a robot driver.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class DrapeState:
    stretch: float  # largest edge length / rest length around the held nodes (1.0: none held)
    past_share: float  # share of nodes beyond the bar, on the far side
    held: int  # nodes held by the grippers

    def to_dict(self) -> dict[str, float]:
        return {"stretch": round(self.stretch, 3), "past_share": round(self.past_share, 3), "held": self.held}


def drape_state(
    nodes: np.ndarray,
    rest: np.ndarray,
    edges: np.ndarray,
    held: list[int],
    bar_centre: np.ndarray,
    far: np.ndarray,
    bar_radius: float,
    rings: int = 2,
) -> DrapeState:
    """`nodes` (N, 3) now, `rest` (N, 3) the flat rest shape, `edges` (E, 2) the mesh edges, `held` the
    held node indices; `far` a horizontal unit vector across the bar toward the side the grippers went
    down. Edges within `rings` edge steps of a held node count for the stretch."""
    nodes, rest, edges = np.asarray(nodes, float), np.asarray(rest, float), np.asarray(edges, int)
    far = np.asarray(far, float)
    beyond = (nodes - np.asarray(bar_centre, float)) @ far > bar_radius
    past = float(beyond.mean()) if len(nodes) else 0.0
    if not held or not len(edges):
        return DrapeState(1.0, past, 0)
    near = np.zeros(len(nodes), dtype=bool)
    near[list(held)] = True
    for _ in range(rings - 1):  # grow the held patch ring by ring along the mesh edges
        touched = near[edges[:, 0]] | near[edges[:, 1]]
        near[edges[touched].ravel()] = True
    around = near[edges[:, 0]] | near[edges[:, 1]]
    e = edges[around]
    length = np.linalg.norm(nodes[e[:, 0]] - nodes[e[:, 1]], axis=1)
    rest_length = np.maximum(np.linalg.norm(rest[e[:, 0]] - rest[e[:, 1]], axis=1), 1e-9)
    return DrapeState(float((length / rest_length).max()), past, len(held))
