"""The top-down pinhole depth camera: world <-> pixel projection and back-projection.

Conventions (see clasp_cli/dsl/scene.py): the camera hangs at `camera_height` above the table point (x0, y0)
and looks straight down; image u (column) runs along +x, image v (row) along -y. Pixel centres have
integer coordinates (OpenCV's convention): pixel (u=0, v=0) covers [-0.5, 0.5] x [-0.5, 0.5].
Depth is the distance along the optical axis, camera_height - z, in metres; the bare table reads
`camera_height`.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

DEFAULT_HEIGHT = 1.2  # metres; above the hanger (0.45 m) and any lifted cloth (workspace top 1.0 m)
DEFAULT_VIEW = 0.9  # metres of table covered by the image width at z = 0
DEFAULT_SIZE = 224


@dataclass(frozen=True)
class Camera:
    width: int = DEFAULT_SIZE
    height: int = DEFAULT_SIZE
    fx: float = DEFAULT_SIZE * DEFAULT_HEIGHT / DEFAULT_VIEW
    fy: float = DEFAULT_SIZE * DEFAULT_HEIGHT / DEFAULT_VIEW
    cx: float = (DEFAULT_SIZE - 1) / 2.0
    cy: float = (DEFAULT_SIZE - 1) / 2.0
    camera_height: float = DEFAULT_HEIGHT  # above the table, metres
    x0: float = 0.0  # table point under the camera
    y0: float = 0.0

    @classmethod
    def top_down(
        cls, size: int = DEFAULT_SIZE, view: float = DEFAULT_VIEW, camera_height: float = DEFAULT_HEIGHT
    ) -> Camera:
        """A square camera centred over the origin whose image covers `view` x `view` metres of table."""
        f = size * camera_height / view
        return cls(size, size, f, f, (size - 1) / 2.0, (size - 1) / 2.0, camera_height)

    @property
    def shape(self) -> tuple[int, int]:
        """(rows, columns) of the images it makes."""
        return (self.height, self.width)

    def project(self, points: np.ndarray) -> np.ndarray:
        """World points (N, 3) -> pixel coordinates (N, 2) as (u, v). Points must lie below the camera."""
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        depth = self.camera_height - p[:, 2]
        u = self.cx + self.fx * (p[:, 0] - self.x0) / depth
        v = self.cy - self.fy * (p[:, 1] - self.y0) / depth
        return np.stack([u, v], axis=1)

    def depth_of(self, points: np.ndarray) -> np.ndarray:
        """Depth (distance along the optical axis) of world points (N, 3)."""
        return self.camera_height - np.asarray(points, dtype=float).reshape(-1, 3)[:, 2]

    def backproject(self, u, v, depth) -> np.ndarray:
        """Pixel (u, v) at `depth` -> world point (3,); arrays of equal shape give (..., 3)."""
        u, v, d = np.asarray(u, dtype=float), np.asarray(v, dtype=float), np.asarray(depth, dtype=float)
        x = self.x0 + (u - self.cx) * d / self.fx
        y = self.y0 - (v - self.cy) * d / self.fy
        return np.stack(np.broadcast_arrays(x, y, self.camera_height - d), axis=-1)

    def pixel_to_table(self, u, v) -> np.ndarray:
        """The table point (z = 0) seen at pixel (u, v)."""
        return self.backproject(u, v, self.camera_height)

    def resized(self, width: int, height: int) -> Camera:
        """The same view at another image size (intrinsics scaled about pixel edges, not centres)."""
        sx, sy = width / self.width, height / self.height
        return replace(
            self,
            width=int(width),
            height=int(height),
            fx=self.fx * sx,
            fy=self.fy * sy,
            cx=(self.cx + 0.5) * sx - 0.5,
            cy=(self.cy + 0.5) * sy - 0.5,
        )

    def cropped(self, u0: int, v0: int, width: int, height: int) -> Camera:
        """The camera of the sub-image image[v0:v0+height, u0:u0+width]."""
        return replace(self, width=int(width), height=int(height), cx=self.cx - u0, cy=self.cy - v0)

    def in_image(self, uv: np.ndarray) -> np.ndarray:
        """Whether pixel coordinates (N, 2) fall on the image."""
        uv = np.asarray(uv, dtype=float).reshape(-1, 2)
        return (
            (uv[:, 0] >= -0.5)
            & (uv[:, 0] < self.width - 0.5)
            & (uv[:, 1] >= -0.5)
            & (uv[:, 1] < self.height - 0.5)
        )

    def view_footprint(self) -> tuple[np.ndarray, np.ndarray]:
        """(lo, hi) corners of the table area (x, y) seen by the image."""
        a = self.pixel_to_table(-0.5, self.height - 0.5)[:2]
        b = self.pixel_to_table(self.width - 0.5, -0.5)[:2]
        return np.minimum(a, b), np.maximum(a, b)
