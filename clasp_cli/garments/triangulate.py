"""Triangulating a flat pattern outline into a cloth mesh of a chosen node spacing.

Boundary: every polygon edge divided into segments of about the spacing (polygon vertices kept, so the
descriptors stay on vertices). Interior: a hexagonal lattice (equilateral triangles, the most isotropic
mass-spring net), kept where it lies at least half a spacing inside the outline. The lattice is anchored at
the origin and is mirror-symmetric about both axes, so a symmetric outline gives a symmetric node set
(the fold metrics use mirror permutations). A Delaunay triangulation of all points (scipy) is then cut
back to the triangles inside the outline; the resulting mesh is checked by `clasp_cli.garments.topology`.
"""

from __future__ import annotations

import math

import numpy as np

SETBACK = 0.5  # lattice points closer to the outline than this many spacings are dropped


def resample_boundary(polygon: np.ndarray, spacing: float) -> tuple[np.ndarray, np.ndarray]:
    """Points along the closed polygon about `spacing` apart, and the index of each polygon vertex in them."""
    points: list[np.ndarray] = []
    corners = np.empty(len(polygon), dtype=np.int64)
    for i, a in enumerate(polygon):
        b = polygon[(i + 1) % len(polygon)]
        n = max(1, int(round(float(np.linalg.norm(b - a)) / spacing)))
        corners[i] = sum(len(p) for p in points)
        t = np.arange(n, dtype=float)[:, None] / n
        points.append(a[None, :] * (1.0 - t) + b[None, :] * t)
    return np.concatenate(points), corners


def inside_polygon(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Even-odd point-in-polygon test, vectorised over points and edges."""
    x, y = points[:, 0:1], points[:, 1:2]
    a = polygon[None, :, :]
    b = np.roll(polygon, -1, axis=0)[None, :, :]
    straddles = (a[..., 1] > y) != (b[..., 1] > y)
    with np.errstate(divide="ignore", invalid="ignore"):
        x_cross = a[..., 0] + (y - a[..., 1]) * (b[..., 0] - a[..., 0]) / (b[..., 1] - a[..., 1])
    return (straddles & (x < x_cross)).sum(axis=1) % 2 == 1


def distance_to_outline(points: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Euclidean distance from each point to the polygon's boundary."""
    a = polygon[None, :, :]
    ab = np.roll(polygon, -1, axis=0)[None, :, :] - a
    ap = points[:, None, :] - a
    t = np.clip((ap * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-18), 0.0, 1.0)
    return np.linalg.norm(ap - t[..., None] * ab, axis=-1).min(axis=1)


def hex_lattice(lo: np.ndarray, hi: np.ndarray, spacing: float) -> np.ndarray:
    """Hexagonal lattice points covering the box [lo, hi], symmetric about x = 0 and y = 0."""
    row = spacing * math.sqrt(3.0) / 2.0
    js = np.arange(math.floor(lo[1] / row) - 1, math.ceil(hi[1] / row) + 2)
    ks = np.arange(math.floor(lo[0] / spacing) - 1, math.ceil(hi[0] / spacing) + 2)
    jj, kk = np.meshgrid(js, ks, indexing="ij")
    x = (kk + 0.5 * (jj % 2)) * spacing
    y = jj * row
    return np.stack([x.ravel(), y.ravel()], axis=1)


def triangulate_outline(
    polygon: np.ndarray, interior: np.ndarray, spacing: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Triangulate a CCW polygon at `spacing`, with `interior` points (K, 2) inserted as vertices.

    Returns (vertices (V, 2), faces (F, 3) counter-clockwise, the vertex index of each polygon vertex,
    the vertex index of each interior point).
    """
    from scipy.spatial import Delaunay  # scipy comes with toppra; imported here to keep start-up light

    boundary, corners = resample_boundary(polygon, spacing)
    lattice = hex_lattice(polygon.min(axis=0), polygon.max(axis=0), spacing)
    keep = inside_polygon(lattice, polygon) & (distance_to_outline(lattice, polygon) >= SETBACK * spacing)
    lattice = lattice[keep]
    if len(interior):
        near = np.linalg.norm(lattice[:, None, :] - interior[None, :, :], axis=-1).min(axis=1)
        lattice = lattice[near >= 0.6 * spacing]
    points = np.concatenate([boundary, interior, lattice])
    tri = Delaunay(points).simplices.astype(np.int64)

    corners_xy = points[tri]  # (F, 3, 2)
    centroid = corners_xy.mean(axis=1)
    midpoints = 0.5 * (corners_xy + np.roll(corners_xy, -1, axis=1))  # edge midpoints
    inside = inside_polygon(centroid, polygon)
    mid_ok = np.ones(len(tri), dtype=bool)
    for e in range(3):  # an edge whose midpoint leaves the outline cuts across a notch (crotch, armpit)
        m = midpoints[:, e, :]
        mid_ok &= inside_polygon(m, polygon) | (distance_to_outline(m, polygon) < 1e-9)
    e1 = corners_xy[:, 1] - corners_xy[:, 0]
    e2 = corners_xy[:, 2] - corners_xy[:, 0]
    area2 = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    faces = tri[inside & mid_ok & (np.abs(area2) > 1e-6 * spacing**2)]
    flip = area2[inside & mid_ok & (np.abs(area2) > 1e-6 * spacing**2)] < 0
    faces[flip] = faces[flip][:, ::-1]  # all counter-clockwise seen from above: normals along +z

    used = np.zeros(len(points), dtype=bool)
    used[faces.ravel()] = True
    remap = np.cumsum(used) - 1
    kp_index = np.arange(len(boundary), len(boundary) + len(interior))
    return points[used], remap[faces], remap[corners], remap[kp_index]
