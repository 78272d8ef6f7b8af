"""The rigid scene as plain geometry: table, hanger bar and open box from a SceneSpec.

One description serves two consumers: the PyBullet world (clasp_cli/sim/world.py makes collision
bodies of it) and the numpy depth renderer (which rasterises `triangles()`), so what the camera sees
is exactly what the cloth collides with.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # the physics worker unpickles parts without loading pydantic
    from clasp_cli.dsl.scene import SceneSpec

from clasp_cli.dsl.arms import BOX_FLOOR_THICKNESS  # noqa: E402, F401 - one definition

TABLE_HALF_SIZE = 3.0  # the table is a 6 m x 6 m slab whose top is z = 0
TABLE_THICKNESS = 0.1
CYLINDER_SEGMENTS = 24


def _yaw_matrix(yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class BoxPart:
    """An axis-aligned box turned by `yaw` about the vertical through its centre."""

    name: str
    centre: tuple[float, float, float]
    half: tuple[float, float, float]
    yaw: float = 0.0

    def triangles(self) -> np.ndarray:
        """(12, 3, 3) world-frame triangles of the box surface."""
        sx, sy, sz = self.half
        corners = np.array([[x, y, z] for z in (-sz, sz) for y in (-sy, sy) for x in (-sx, sx)])
        quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
        tris = [(a, b, c) for a, b, c, d in quads] + [(a, c, d) for a, b, c, d in quads]
        world = corners @ _yaw_matrix(self.yaw).T + np.asarray(self.centre)
        return world[np.array(tris)]


@dataclass(frozen=True)
class CylinderPart:
    """A horizontal bar along direction `yaw` (radians from +x)."""

    name: str
    centre: tuple[float, float, float]
    radius: float
    length: float
    yaw: float = 0.0

    def triangles(self) -> np.ndarray:
        """(4 * segments, 3, 3) world-frame triangles: the side and the two end caps."""
        a = np.linspace(0.0, 2.0 * math.pi, CYLINDER_SEGMENTS, endpoint=False)
        ring = np.stack([np.zeros_like(a), self.radius * np.cos(a), self.radius * np.sin(a)], axis=1)
        h = self.length / 2.0
        left, right = ring + [-h, 0.0, 0.0], ring + [h, 0.0, 0.0]
        tris = []
        for i in range(CYLINDER_SEGMENTS):
            j = (i + 1) % CYLINDER_SEGMENTS
            tris += [(left[i], left[j], right[j]), (left[i], right[j], right[i])]
            tris += [((-h, 0.0, 0.0), left[j], left[i]), ((h, 0.0, 0.0), right[i], right[j])]
        local = np.array(tris, dtype=float)
        return local @ _yaw_matrix(self.yaw).T + np.asarray(self.centre)


Part = BoxPart | CylinderPart


def table_part() -> BoxPart:
    return BoxPart(
        "table", (0.0, 0.0, -TABLE_THICKNESS / 2), (TABLE_HALF_SIZE, TABLE_HALF_SIZE, TABLE_THICKNESS / 2)
    )


def scene_parts(spec: SceneSpec | None) -> list[Part]:
    """The rigid parts besides the table: the hanger bar and the box floor and walls, where present."""
    parts: list[Part] = []
    if spec is None:
        return parts
    if spec.hanger is not None:
        h = spec.hanger
        parts.append(CylinderPart("hanger", h.position, h.radius, h.length, math.radians(h.yaw_deg)))
    if spec.box is not None:
        b = spec.box
        yaw = math.radians(b.yaw_deg)
        rot = _yaw_matrix(yaw)
        ix, iy = b.inner_size[0] / 2, b.inner_size[1] / 2
        t, hz = b.wall_thickness, b.wall_height / 2

        def place(name: str, local: tuple[float, float, float], half: tuple[float, float, float]) -> BoxPart:
            centre = rot @ np.asarray(local) + np.array([b.position[0], b.position[1], 0.0])
            return BoxPart(name, (float(centre[0]), float(centre[1]), float(centre[2])), half, yaw)

        parts.append(
            place("box floor", (0.0, 0.0, BOX_FLOOR_THICKNESS / 2), (ix, iy, BOX_FLOOR_THICKNESS / 2))
        )
        parts.append(place("box wall +x", (ix + t / 2, 0.0, hz), (t / 2, iy + t, hz)))
        parts.append(place("box wall -x", (-ix - t / 2, 0.0, hz), (t / 2, iy + t, hz)))
        parts.append(place("box wall +y", (0.0, iy + t / 2, hz), (ix, t / 2, hz)))
        parts.append(place("box wall -y", (0.0, -iy - t / 2, hz), (ix, t / 2, hz)))
    return parts


def box_floor_z(spec: SceneSpec | None) -> float:
    """Height of the surface cloth rests on inside the box (0.0 when there is no box: the table)."""
    return spec.floor_z() if spec is not None else 0.0


def scene_triangles(spec: SceneSpec | None) -> np.ndarray:
    """All rigid triangles above the table, (T, 3, 3); the table itself is the renderer's background."""
    parts = scene_parts(spec)
    if not parts:
        return np.zeros((0, 3, 3))
    return np.concatenate([part.triangles() for part in parts])
