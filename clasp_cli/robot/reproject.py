"""A real camera's depth frame, seen as the detector was trained to see: a top-down view of the table.

Every pixel with depth is back-projected with the camera's intrinsics (OpenCV optical frame: x right,
y down, z forward), carried into the table frame (z up, table top at z = 0) and projected into a virtual
top-down camera (clasp_cli/sim/camera.py, the simulator's: the image scale the detector learnt), keeping
the nearest surface per pixel. A camera mounted at an angle, or at another height or resolution, then
gives the detector the image it knows, and keypoints back-project to table coordinates exactly as in
simulation. Pixels no point lands on are filled from their neighbours (sampling gaps on the cloth) or
read as bare table (what the camera could not see: occluded by the cloth's own edge, or out of view).
"""

from __future__ import annotations

import warnings

import numpy as np

from clasp_cli.robot.intrinsics import Intrinsics
from clasp_cli.robot.transforms import apply

FILL_PASSES = 2  # 3x3 neighbour fills for sampling gaps (a real camera coarser than the virtual one)


def camera_points(depth: np.ndarray, intrinsics: Intrinsics) -> np.ndarray:
    """(N, 3) points in the camera's optical frame for every pixel with depth (NaN-free)."""
    rows, cols = np.nonzero(np.isfinite(depth))
    z = depth[rows, cols]
    x = (cols - intrinsics.cx) * z / intrinsics.fx
    y = (rows - intrinsics.cy) * z / intrinsics.fy
    return np.stack([x, y, z], axis=1)


def to_top_down(depth: np.ndarray, intrinsics: Intrinsics, table_from_camera: np.ndarray, view) -> np.ndarray:
    """The frame as a depth image of the virtual top-down camera `view` (a sim.camera.Camera)."""
    points = apply(table_from_camera, camera_points(depth, intrinsics))
    below = points[:, 2] < view.camera_height - 1e-6
    points = points[below]
    uv = view.project(points)
    u = np.rint(uv[:, 0]).astype(np.int64)
    v = np.rint(uv[:, 1]).astype(np.int64)
    inside = (u >= 0) & (u < view.width) & (v >= 0) & (v < view.height)
    u, v = u[inside], v[inside]
    d = view.camera_height - points[inside, 2]
    image = np.full(view.width * view.height, np.inf)
    np.minimum.at(image, v * view.width + u, d)  # z-buffer: the nearest surface wins
    image = image.reshape(view.height, view.width)
    image = _fill_gaps(image)
    table = float(view.camera_height)
    return np.where(np.isfinite(image), np.minimum(image, table), table)


def _fill_gaps(image: np.ndarray) -> np.ndarray:
    """Pixels nothing landed on take the median of their landed 3x3 neighbours (when at least 5 of 8
    landed: a sampling gap inside a surface, not the edge of what the camera saw)."""
    out = image.copy()
    for _ in range(FILL_PASSES):
        empty = ~np.isfinite(out)
        if not empty.any():
            break
        padded = np.pad(out, 1, constant_values=np.inf)
        stack = np.stack(
            [
                padded[1 + dv : 1 + dv + out.shape[0], 1 + du : 1 + du + out.shape[1]]
                for dv in (-1, 0, 1)
                for du in (-1, 0, 1)
                if dv or du
            ]  # fmt: skip
        )
        landed = np.isfinite(stack)
        enough = empty & (landed.sum(axis=0) >= 5)
        if not enough.any():
            break
        with warnings.catch_warnings():  # all-NaN neighbourhoods are expected: not filled (enough)
            warnings.simplefilter("ignore", RuntimeWarning)
            median = np.nanmedian(np.where(landed, stack, np.nan), axis=0)
        out[enough] = median[enough]
    return out
