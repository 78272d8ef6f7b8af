"""Paper-folding geometry: the garment as stacked polygons, folded over straight lines.

A plan names contact points by where keypoints lay on the flat garment, so after a fold the planner must
know where the cloth now is: folding reflects the part of every layer on the moving side across the fold
line. The new edge points (e.g. the crease of a half fold, which lies where "top middle" and "bottom
middle" were) are then grasped by those locations.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

_EPS = 1e-9


@dataclass(frozen=True)
class FoldLine:
    """The line {p : p . direction = offset}; the side with p . direction < offset moves across it."""

    direction: np.ndarray  # unit vector along which the moving side travels
    offset: float

    def signed(self, point: np.ndarray) -> float:
        """Positive on the side that stays, negative on the side that moves."""
        return float(np.dot(point, self.direction)) - self.offset

    def reflect(self, point: np.ndarray) -> np.ndarray:
        return point - 2.0 * self.signed(point) * self.direction


@dataclass
class Vertex:
    point: np.ndarray
    appendage: bool = False  # a sleeve tip: excluded when measuring "a third of the garment"


@dataclass
class ClothState:
    """Layers of cloth as polygons (lists of vertices) in the layout's frame."""

    layers: list[list[Vertex]] = field(default_factory=list)

    def vertices(self) -> list[Vertex]:
        return [v for layer in self.layers for v in layer]

    def extent(self, direction: np.ndarray, body_only: bool = True) -> tuple[float, float]:
        """Smallest and largest projection of the cloth on a direction (of its body, sleeves aside)."""
        verts = [v for v in self.vertices() if not (body_only and v.appendage)] or self.vertices()
        values = [float(np.dot(v.point, direction)) for v in verts]
        return min(values), max(values)

    def moving_vertices(self, line: FoldLine) -> list[Vertex]:
        """Vertices on the moving side of a fold line (not on the line itself)."""
        return [v for v in self.vertices() if line.signed(v.point) < -_EPS]

    def fold(self, line: FoldLine) -> ClothState:
        """The state after folding: each layer split by the line, the moving part reflected on top."""
        stay: list[list[Vertex]] = []
        moved: list[list[Vertex]] = []
        for layer in self.layers:
            kept = _clip(layer, line, keep_moving=False)
            if len(kept) >= 3:
                stay.append(kept)
            part = _clip(layer, line, keep_moving=True)
            if len(part) >= 3:
                moved.append([Vertex(line.reflect(v.point), v.appendage) for v in reversed(part)])
        # Moved layers land on top, the last-moved layer topmost (reversed order of the stack).
        return ClothState(stay + moved[::-1])

    def covers(self, point: np.ndarray, tolerance: float) -> bool:
        """Whether some layer contains the point (or lies within tolerance of it)."""
        return any(_inside(point, [v.point for v in layer], tolerance) for layer in self.layers)


def _clip(polygon: list[Vertex], line: FoldLine, keep_moving: bool) -> list[Vertex]:
    """Sutherland-Hodgman clip of a polygon to one side of a line."""

    def inside(v: Vertex) -> bool:
        s = line.signed(v.point)
        return s <= _EPS if keep_moving else s >= -_EPS

    out: list[Vertex] = []
    n = len(polygon)
    for i in range(n):
        current, following = polygon[i], polygon[(i + 1) % n]
        if inside(current):
            out.append(current)
        if inside(current) != inside(following):
            a, b = line.signed(current.point), line.signed(following.point)
            t = a / (a - b)
            out.append(Vertex(current.point + t * (following.point - current.point)))
    return _dedupe(out)


def _dedupe(vertices: list[Vertex]) -> list[Vertex]:
    out: list[Vertex] = []
    for v in vertices:
        if not out or np.linalg.norm(out[-1].point - v.point) > 1e-7:
            out.append(v)
    if len(out) > 1 and np.linalg.norm(out[0].point - out[-1].point) <= 1e-7:
        out.pop()
    return out


def _inside(point: np.ndarray, polygon: list[np.ndarray], tolerance: float) -> bool:
    x, y = point
    crossings = False
    n = len(polygon)
    for i in range(n):
        (x1, y1), (x2, y2) = polygon[i], polygon[(i + 1) % n]
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            crossings = not crossings
    if crossings:
        return True
    return any(_segment_distance(point, polygon[i], polygon[(i + 1) % n])[0] <= tolerance for i in range(n))


def _segment_distance(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> tuple[float, float]:
    """Distance from p to segment ab, and the fraction along ab of the closest point."""
    ab = b - a
    length2 = float(np.dot(ab, ab))
    if length2 < _EPS:
        return float(np.linalg.norm(p - a)), 0.0
    t = min(1.0, max(0.0, float(np.dot(p - a, ab)) / length2))
    return float(np.linalg.norm(p - (a + t * ab))), t


segment_distance = _segment_distance


def contact_points(state: ClothState, line: FoldLine, single: bool, candidates) -> list[Vertex]:
    """Where to hold the moving side of a fold: its far edge, by one or two points.

    `candidates(vertex) -> bool` says whether a vertex can be named in a plan (visible, or on a segment
    between visible keypoints). One point: the farthest from the line (a corner for diagonal folds, the
    tip for a sleeve). Two points: the pair of far points most spread along the fold line, scored as
    spread plus distance from the line; taken from the body first (shoulder and hem, the sleeve follows
    the shoulder), from the sleeves too only when the body offers no pair.
    """
    moving = [v for v in state.moving_vertices(line) if candidates(v)]
    if not moving:
        return []
    farthest = max(moving, key=lambda v: -line.signed(v.point))
    if single:
        return [farthest]
    along = np.array([-line.direction[1], line.direction[0]])
    low, high = state.extent(along, body_only=False)
    for pool in ([v for v in moving if not v.appendage], moving):
        pair = _far_pair(pool, line, along, 0.3 * (high - low))
        if pair is not None:
            return pair
    return [farthest]  # the moving side ends in a point: hold it with one arm


def _far_pair(
    pool: list[Vertex], line: FoldLine, along: np.ndarray, min_spread: float
) -> list[Vertex] | None:
    if len(pool) < 2:
        return None
    depth = {id(v): -line.signed(v.point) for v in pool}
    reach = max(depth.values())
    band = [v for v in pool if depth[id(v)] >= 0.4 * reach]
    best: tuple[float, Vertex, Vertex] | None = None
    for i, a in enumerate(band):
        for b in band[i + 1 :]:
            spread = abs(float(np.dot(a.point - b.point, along)))
            score = spread + depth[id(a)] + depth[id(b)]
            if spread >= min_spread and (best is None or score > best[0] + 1e-9):
                best = (score, a, b)
    if best is None:
        return None
    a, b = best[1].point, best[2].point
    # Name the points in a stable order: left before right, or top before bottom for an upright edge.
    axis = 0 if abs(a[0] - b[0]) >= abs(a[1] - b[1]) else 1
    return [best[1], best[2]] if a[axis] <= b[axis] else [best[2], best[1]]
