"""Depth images without PyBullet: a vectorised numpy z-buffer over the cloth and rigid-scene triangles.

Pixel (u, v) is covered by a triangle when its centre lies inside the projected triangle; depth is
interpolated perspective-correctly (1/depth is linear in the image). Triangles are grouped by the size
of their pixel bounding box, so each group is one array operation: cloth triangles cover a handful of
pixels, box walls thousands. The static rigid scene is rendered once per (camera, scene) and cached;
the table is the background (depth = camera height). Measured: docs/sim.md.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from clasp_cli.dsl.keypoints import Keypoint, KeypointSet
from clasp_cli.dsl.scene import SceneSpec
from clasp_cli.garments.ontology import DESCRIPTORS
from clasp_cli.sim.camera import Camera
from clasp_cli.sim.rigid import scene_triangles

VISIBILITY_TOL = 0.004  # m; a cloth layer lying on another is about 2 collision margins (6 mm) above it
_FONT_SCALE = 0.4
_MAX_CANDIDATES = 2_000_000  # pixel candidates per array operation (memory bound, about 100 MB)


def rasterize(camera: Camera, triangles: np.ndarray) -> np.ndarray:
    """Depth (H, W) float64 of world triangles (T, 3, 3); +inf where no triangle covers a pixel centre."""
    h, w = camera.height, camera.width
    zbuf = np.full(h * w, np.inf)
    tris = np.asarray(triangles, dtype=float).reshape(-1, 3, 3)
    if len(tris) == 0:
        return zbuf.reshape(h, w)
    depth = camera.camera_height - tris[..., 2]  # (T, 3)
    tris = tris[(depth > 1e-6).all(axis=1)]  # a triangle reaching the camera plane is not drawn
    depth = depth[(depth > 1e-6).all(axis=1)]
    uv = camera.project(tris.reshape(-1, 3)).reshape(-1, 3, 2)
    lo = np.ceil(uv.min(axis=1) - 1e-9).astype(np.int64)
    hi = np.floor(uv.max(axis=1) + 1e-9).astype(np.int64)
    lo = np.maximum(lo, 0)
    hi = np.minimum(hi, [w - 1, h - 1])
    extent = (hi - lo + 1).max(axis=1)
    keep = (hi >= lo).all(axis=1)
    # Size class: the smallest power of two covering the bounding box.
    size = np.where(keep, 2 ** np.ceil(np.log2(np.maximum(extent, 1))).astype(np.int64), 0)
    for k in np.unique(size[size > 0]):
        members = np.flatnonzero(size == k)
        per_chunk = max(1, _MAX_CANDIDATES // int(k * k))
        for start in range(0, len(members), per_chunk):
            idx = members[start : start + per_chunk]
            _draw(zbuf, w, h, int(k), uv[idx], 1.0 / depth[idx], lo[idx])
    return zbuf.reshape(h, w)


def _draw(
    zbuf: np.ndarray, w: int, h: int, k: int, uv: np.ndarray, inv_depth: np.ndarray, lo: np.ndarray
) -> None:
    """Z-buffer the triangles of one size class (bounding boxes at most k x k pixels)."""
    offsets = np.arange(k)
    pu = lo[:, 0:1, None] + offsets[None, None, :]  # (T, 1, k)
    pv = lo[:, 1:2, None] + offsets[None, :, None]  # (T, k, 1)
    pu, pv = np.broadcast_arrays(pu, pv)
    pu = pu.reshape(len(uv), -1).astype(float)
    pv = pv.reshape(len(uv), -1).astype(float)
    (u0, v0), (u1, v1), (u2, v2) = (uv[:, i, :].T[..., None] for i in range(3))
    area = (u1 - u0) * (v2 - v0) - (u2 - u0) * (v1 - v0)
    ok = np.abs(area[:, 0]) > 1e-12
    area = np.where(np.abs(area) > 1e-12, area, 1.0)
    b0 = ((u1 - pu) * (v2 - pv) - (u2 - pu) * (v1 - pv)) / area
    b1 = ((u2 - pu) * (v0 - pv) - (u0 - pu) * (v2 - pv)) / area
    b2 = 1.0 - b0 - b1
    eps = -1e-9  # pixel centres on a shared edge belong to both triangles: no cracks
    inside = (b0 >= eps) & (b1 >= eps) & (b2 >= eps) & ok[:, None] & (pu < w) & (pv < h)
    inv = b0 * inv_depth[:, 0:1] + b1 * inv_depth[:, 1:2] + b2 * inv_depth[:, 2:3]
    inside &= inv > 0
    pixel = (pv * w + pu).astype(np.int64)[inside]
    np.minimum.at(zbuf, pixel, 1.0 / inv[inside])


@lru_cache(maxsize=32)
def _rigid_depth(camera: Camera, scene_json: str) -> np.ndarray:
    spec = SceneSpec.model_validate_json(scene_json)
    depth = np.minimum(rasterize(camera, scene_triangles(spec)), camera.camera_height)
    depth.setflags(write=False)
    return depth


def rigid_depth(camera: Camera, scene_spec: SceneSpec | None) -> np.ndarray:
    """Depth of the empty scene: the table (camera height) with the hanger and box drawn over it."""
    return _rigid_depth(camera, (scene_spec or SceneSpec()).model_dump_json())


def render_depth(
    camera: Camera, vertices: np.ndarray, faces: np.ndarray, scene_spec: SceneSpec | None = None
) -> np.ndarray:
    """Depth image (H, W) float32 in metres of the cloth (node positions, faces) over the rigid scene."""
    cloth = rasterize(camera, np.asarray(vertices, dtype=float)[np.asarray(faces)])
    return np.minimum(cloth, rigid_depth(camera, scene_spec)).astype(np.float32)


def visible_points(camera: Camera, depth: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(N,) bool: each world point is in the image and not covered (see `project_keypoints`)."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    uv = camera.project(points)
    visible = camera.in_image(uv)
    col = np.clip(np.round(uv[:, 0]), 0, camera.width - 1).astype(np.int64)
    row = np.clip(np.round(uv[:, 1]), 0, camera.height - 1).astype(np.int64)
    seen = np.asarray(depth, dtype=float)[row, col]
    return visible & (camera.depth_of(points) <= seen + VISIBILITY_TOL)


def project_keypoints(
    camera: Camera, depth: np.ndarray, keypoints_3d: dict[str, np.ndarray], garment
) -> KeypointSet:
    """Pixel positions of 3-D keypoints, each marked visible unless something covers it in `depth`.

    A keypoint is visible when it is in the image and the surface seen at its pixel is not nearer than
    its own depth minus VISIBILITY_TOL. The pixel centre is at most 0.7 px off the point, so on cloth
    steeper than about 50 degrees the sampled surface can be its own sheet a few mm nearer: such points
    may read as hidden (a hanging garment seen edge-on, which a camera barely sees either). A layer
    lying on another sits about 6 mm above it, more than the tolerance. `garment` is a GarmentMesh or a
    category name.
    """
    category = garment if isinstance(garment, str) else garment.category
    names = [n for n in DESCRIPTORS[category] if n in keypoints_3d]
    if not names:
        return KeypointSet(garment=category, image_size=(camera.width, camera.height), keypoints={})
    points = np.array([np.asarray(keypoints_3d[n], dtype=float) for n in names])
    uv = camera.project(points)
    visible = visible_points(camera, depth, points)
    out = {
        name: Keypoint(u=round(float(uv[i, 0]), 3), v=round(float(uv[i, 1]), 3), visible=bool(visible[i]))
        for i, name in enumerate(names)
    }
    return KeypointSet(garment=category, image_size=(camera.width, camera.height), keypoints=out)


def depth_to_png(depth: np.ndarray, keypoints: KeypointSet | None = None, scale: int = 2) -> np.ndarray:
    """A colour-mapped picture (H*scale, W*scale, 3) uint8 RGB of a depth image, keypoints labelled, in
    the house style (clasp_cli/pictures.py; no colour bar or caption: `depth_picture` adds those)."""
    from clasp_cli.pictures import depth_picture

    return depth_picture(depth, keypoints, upscale=scale, bar=False)


def png_bytes(rgb: np.ndarray) -> bytes:
    """PNG file contents of an RGB uint8 image (deterministic: same pixels, same bytes)."""
    import cv2

    ok, buffer = cv2.imencode(".png", np.ascontiguousarray(rgb[:, :, ::-1]))
    if not ok:  # pragma: no cover - cv2 encodes any uint8 image
        raise RuntimeError("PNG encoding failed")
    return buffer.tobytes()
