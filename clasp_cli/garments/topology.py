"""Checks that a triangle mesh is a clean cloth sheet: what PyBullet's mass-spring cloth needs.

A single-layer garment must be a topological disk: every edge shared by at most two triangles
(edge-manifold), one fan of triangles around every vertex (vertex-manifold), consistently oriented
triangles, no degenerate ones, one boundary loop, one connected piece.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class MeshReport:
    vertices: int
    faces: int
    edges: int
    boundary_edges: int
    boundary_loops: int
    components: int
    max_faces_per_edge: int
    inconsistent_edges: int  # directed edges used twice: neighbouring triangles wound oppositely
    nonmanifold_vertices: int
    unused_vertices: int
    min_area: float
    min_angle_deg: float
    euler: int

    def problems(self) -> list[str]:
        """Why the mesh is not a clean disk; empty when it is."""
        out = []
        if self.max_faces_per_edge > 2:
            out.append(f"an edge is shared by {self.max_faces_per_edge} triangles")
        if self.inconsistent_edges:
            out.append(f"{self.inconsistent_edges} edges between oppositely wound triangles")
        if self.nonmanifold_vertices:
            out.append(f"{self.nonmanifold_vertices} non-manifold vertices")
        if self.unused_vertices:
            out.append(f"{self.unused_vertices} vertices in no triangle")
        if self.components != 1:
            out.append(f"{self.components} connected pieces")
        if self.boundary_loops != 1 or self.euler != 1:
            out.append(f"not a disk: {self.boundary_loops} boundary loops, Euler characteristic {self.euler}")
        if self.min_area <= 0:
            out.append("degenerate (zero-area) triangles")
        return out


def _components(n: int, pairs: np.ndarray) -> int:
    """Connected components of the graph on n nodes with edges `pairs` (E, 2)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    return int(connected_components(graph, directed=False)[0])


def edge_list(faces: np.ndarray) -> np.ndarray:
    """Unique undirected edges (E, 2), smaller index first."""
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    return np.unique(np.sort(e, axis=1), axis=0)


def check_mesh(vertices: np.ndarray, faces: np.ndarray) -> MeshReport:
    """Topology and quality figures of a triangle mesh (vertices (N, 2|3), faces (F, 3))."""
    v = np.asarray(vertices, dtype=float)
    if v.shape[1] == 2:
        v = np.concatenate([v, np.zeros((len(v), 1))], axis=1)
    f = np.asarray(faces, dtype=np.int64)
    directed = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    _, directed_counts = np.unique(directed, axis=0, return_counts=True)
    undirected, counts = np.unique(np.sort(directed, axis=1), axis=0, return_counts=True)
    boundary = undirected[counts == 1]

    # Vertex-manifold: one fan per vertex. With every edge in at most two triangles, a closed fan has as
    # many edges as triangles and an open one (on the boundary, two boundary edges) one edge more; a
    # second fan at a vertex shows up in these counts or, for two closed fans, in the Euler number.
    n = len(v)
    faces_at = np.bincount(f.ravel(), minlength=n)
    edges_at = np.bincount(undirected.ravel(), minlength=n)
    boundary_at = np.bincount(boundary.ravel(), minlength=n)
    used_mask = faces_at > 0
    fan_ok = np.where(boundary_at == 0, edges_at == faces_at, (boundary_at == 2) & (edges_at == faces_at + 1))
    nonmanifold = int((used_mask & ~fan_ok).sum())

    # Boundary loops: components of the boundary-edge graph.
    loops = 0
    if len(boundary):
        nodes = np.unique(boundary)
        loops = _components(len(nodes), np.searchsorted(nodes, boundary))

    p = v[f]
    a, b, c = p[:, 1] - p[:, 0], p[:, 2] - p[:, 1], p[:, 0] - p[:, 2]
    area = 0.5 * np.linalg.norm(np.cross(a, -c), axis=1)
    angles = []
    for x, y in ((a, -c), (b, -a), (c, -b)):
        cos = (x * y).sum(1) / np.maximum(np.linalg.norm(x, axis=1) * np.linalg.norm(y, axis=1), 1e-300)
        angles.append(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))
    used = np.unique(f)
    return MeshReport(
        vertices=len(v),
        faces=len(f),
        edges=len(undirected),
        boundary_edges=len(boundary),
        boundary_loops=loops,
        components=_components(len(used), np.searchsorted(used, undirected)),
        max_faces_per_edge=int(counts.max()) if len(counts) else 0,
        inconsistent_edges=int((directed_counts > 1).sum()),
        nonmanifold_vertices=nonmanifold,
        unused_vertices=len(v) - len(used),
        min_area=float(area.min()) if len(area) else 0.0,
        min_angle_deg=float(np.min(angles)) if len(f) else 0.0,
        euler=len(used) - len(undirected) + len(f),
    )
