"""The two grippers: kinematic points that hold cloth nodes, whichever engine simulates them.

What is grasped is decided here, the same for every backend: the cloth nodes within a radius of the grasp
point, nearest first; the engine's `Hands` then attach them so the held patch moves rigidly with the
gripper (PyBullet: soft-body anchors on a massless body without collision shape; MuJoCo: connect
equalities to a mocap body). Releasing detaches them.

Only the patch of the nearest node is taken: the nodes within the radius that are connected to it through
mesh edges inside the radius. On a crumpled pile a 3 cm ball also reaches nodes of the layers underneath;
anchoring those together and lifting drags kinematic nodes through the layer between them, and the
self-collision solve exploded (90 km/s within 6 steps). A pinch from above takes the top layer.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from clasp_cli.dsl.arms import ARMS, HOME  # noqa: E402, F401 - one definition (dsl/arms.py)
from clasp_cli.sim.params import Workspace


@dataclass(frozen=True)
class GraspResult:
    ok: bool
    reason: str
    nodes: list[int] = field(default_factory=list)


@dataclass(frozen=True)
class MoveResult:
    ok: bool
    reason: str = ""


@dataclass(frozen=True)
class GripperState:
    position: np.ndarray  # (3,)
    nodes: tuple[int, ...]  # cloth nodes it holds, nearest to the grasp point first


class Hands(Protocol):
    """What an engine does for the grippers; Grippers decides what and checks where."""

    def place(self, arm: str, point: np.ndarray) -> None:
        """Put the arm's gripper at `point` (tracked exactly from the next step on)."""

    def attach(self, arm: str, nodes: list[int]) -> list[int]:
        """Hold `nodes` (nearest first) at their current offsets from the gripper; returns those held
        (an engine may hold fewer)."""

    def detach(self, arm: str) -> None:
        """Let go of everything the arm holds."""


class Grippers:
    """Both arms' positions and held nodes; the engine's Hands make them physical."""

    def __init__(
        self, hands: Hands, workspace: Workspace, edges: np.ndarray, faces: np.ndarray | None = None
    ):
        self._hands = hands
        self._edges = np.asarray(edges, dtype=np.int64).reshape(-1, 2)
        # triangles, for the stack grasp: every layer whose cloth lies under the fingers
        self._faces = None if faces is None else np.asarray(faces, dtype=np.int64).reshape(-1, 3)
        self.workspace = workspace
        self.positions = {arm: np.array(HOME[arm], dtype=float) for arm in ARMS}
        self.held: dict[str, list[int]] = {arm: [] for arm in ARMS}
        self.offsets: dict[str, np.ndarray] = {arm: np.zeros((0, 3)) for arm in ARMS}  # node - gripper

    def check_arm(self, arm: str) -> None:
        if arm not in self.positions:
            raise ValueError(f"unknown arm {arm!r}; expected one of {', '.join(ARMS)}")

    def outside(self, arm: str, point: np.ndarray) -> str:
        """Why `point` is not a valid gripper position ('' when it is)."""
        if not np.all(np.isfinite(point)):
            return f"{arm} gripper target {point.tolist()} is not finite"
        if not self.workspace.contains(point):
            x, y, z = (float(c) for c in point)
            return (
                f"{arm} gripper target ({x:.3f}, {y:.3f}, {z:.3f}) m is outside the workspace box "
                f"{self.workspace.lo} .. {self.workspace.hi}"
            )
        return ""

    def move(self, arm: str, point: np.ndarray) -> None:
        """Place the gripper (no checks: the caller has validated the point)."""
        self.positions[arm] = point
        self._hands.place(arm, point)

    def grasp(
        self, arm: str, point: np.ndarray, radius: float, nodes: np.ndarray, stack_radius: float = 0.0
    ) -> GraspResult:
        """Anchor the nodes (current positions `nodes`, (N, 3)) within `radius` of `point` to `arm`.

        `stack_radius` > 0: the fingers pinch the whole stack under the point, every layer whose nodes lie
        within `stack_radius` of it horizontally (what a parallel gripper closing at the table takes from
        a folded garment), instead of the one patch connected to the nearest node: holding only the layer
        the keypoint lies in left the other layers of a folded towel behind, and the third fold of
        "fold the towel three times" 10-17 cm short (docs/sim.md, "Grasping a stack")."""
        self.check_arm(arm)
        point = np.asarray(point, dtype=float).reshape(3)
        if self.held[arm]:
            return GraspResult(
                False, f"the {arm} gripper already holds {len(self.held[arm])} nodes; release first"
            )
        if not radius > 0:
            return GraspResult(False, f"grasp radius must be positive, got {radius}")
        reason = self.outside(arm, point)
        if reason:
            return GraspResult(False, reason)
        distance = np.linalg.norm(nodes - point, axis=1)
        order = np.argsort(distance, kind="stable")
        if distance[order[0]] > radius:
            return GraspResult(
                False,
                f"no cloth within {radius * 100:.1f} cm of ({point[0]:.3f}, {point[1]:.3f}, {point[2]:.3f}); "
                f"the nearest node is {distance[order[0]] * 100:.1f} cm away",
            )
        if stack_radius > 0:
            reach = np.linalg.norm(nodes[:, :2] - point[:2], axis=1) <= stack_radius
            reach[order[0]] = True  # the nearest node is always in the fingers
            if self._faces is not None:  # every layer whose cloth is under the fingers, node or not
                reach[layers_under(nodes, self._faces, point, stack_radius)] = True
        else:
            reach = distance <= radius
        reach[self.held[_other(arm)]] = False  # a node held by the other arm stays with it
        free = order[reach[order]]  # reachable nodes, nearest first
        if stack_radius > 0:
            within = [int(i) for i in free]
        else:
            patch = _patch(int(free[0]), reach, self._edges) if len(free) else reach
            within = [int(i) for i in free if patch[i]]
        if not within:
            return GraspResult(False, f"all cloth within reach is already held by the {_other(arm)} gripper")
        self.move(arm, point)
        within = self._hands.attach(arm, within)
        self.held[arm] = within
        self.offsets[arm] = nodes[within] - point
        return GraspResult(True, f"{arm} gripper holds {len(within)} nodes", list(within))

    def release(self, arm: str) -> list[int]:
        """Drop whatever the arm holds; returns the released nodes."""
        self.check_arm(arm)
        self._hands.detach(arm)
        released, self.held[arm] = self.held[arm], []
        self.offsets[arm] = np.zeros((0, 3))
        return released

    def worst_lag(self, nodes: np.ndarray) -> tuple[str, float]:
        """The arm whose held nodes are farthest from where it holds them, and that distance (m)."""
        worst = ("", 0.0)
        for arm in ARMS:
            if self.held[arm]:
                lag = float(
                    np.linalg.norm(
                        nodes[self.held[arm]] - self.positions[arm] - self.offsets[arm], axis=1
                    ).max()
                )
                worst = max(worst, (arm, lag), key=lambda w: w[1])
        return worst

    def state(self) -> dict[str, GripperState]:
        return {arm: GripperState(self.positions[arm].copy(), tuple(self.held[arm])) for arm in ARMS}


def _patch(seed: int, allowed: np.ndarray, edges: np.ndarray) -> np.ndarray:
    """Nodes reachable from `seed` along mesh edges whose both ends are `allowed` (bounded BFS)."""
    usable = edges[allowed[edges[:, 0]] & allowed[edges[:, 1]]]
    inside = np.zeros(len(allowed), dtype=bool)
    inside[seed] = True
    for _ in range(len(allowed)):  # each round adds at least one node or stops
        grow = inside[usable[:, 0]] ^ inside[usable[:, 1]]
        if not grow.any():
            break
        inside[usable[grow].ravel()] = True
    return inside


def _other(arm: str) -> str:
    return ARMS[1 - ARMS.index(arm)]


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from the 2-D point p to each segment a[i]-b[i] ((F, 2) arrays)."""
    ab = b - a
    t = np.clip(np.einsum("ij,ij->i", p - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-18), 0, 1)
    return np.linalg.norm(a + t[:, None] * ab - p, axis=1)


def layers_under(nodes: np.ndarray, faces: np.ndarray, point: np.ndarray, reach: float) -> np.ndarray:
    """For every triangle whose top-down outline comes within `reach` of `point` (horizontally), its
    vertex nearest the point: one node of each layer of a stack under the fingers.

    Why faces and not only nodes: the nodes of a 2.5 cm mesh are sparse under a 1.5 cm finger column. On a
    towel folded twice, the column at a folded corner held 1-2 of its 8 nodes (two of the four layers),
    and the third fold carried those layers and left the rest (fold error 8-10%, issue 12). A layer lies
    between the fingers when its cloth does, whether or not one of its nodes happens to."""
    p = np.asarray(point, dtype=float)[:2]
    tri = nodes[faces][:, :, :2]  # (F, 3, 2)
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]

    # inside: the point is on the same side of all three edges (either winding)
    def side(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        return (v[:, 0] - u[:, 0]) * (p[1] - u[:, 1]) - (v[:, 1] - u[:, 1]) * (p[0] - u[:, 0])

    s1, s2, s3 = side(a, b), side(b, c), side(c, a)
    inside = ((s1 >= 0) & (s2 >= 0) & (s3 >= 0)) | ((s1 <= 0) & (s2 <= 0) & (s3 <= 0))
    gap = np.minimum.reduce([_segment_distance(p, u, v) for u, v in ((a, b), (b, c), (c, a))])
    near = np.flatnonzero(inside | (gap <= reach))
    if not len(near):
        return np.zeros(0, dtype=np.int64)
    corner = np.argmin(np.linalg.norm(tri[near] - p, axis=2), axis=1)
    return np.unique(faces[near, corner])
