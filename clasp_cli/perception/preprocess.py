"""Depth pre-processing shared by training and detection, for simulated and real depth alike.

depth (H, W) metres, 0 = missing  ->  crop/resize to the model's square input  ->  table plane by
RANSAC  ->  hole filling (OpenCV inpainting) and median smoothing  ->  garment mask (height above the
table)  ->  the network input: 0 on the table, 0.5 + 10 x height (m) on the garment.

The plane is fitted to inverse depth, 1/z = a*u + b*v + c, which is exactly linear in pixels for any
plane seen by a pinhole camera, so no intrinsics are needed. Training runs every frame through this
same function, so a real camera's frame reaches the network in the form the network learnt.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

MIN_GARMENT_HEIGHT = 0.002  # metres above the table: a lying cloth rests 3 mm high in the simulator,
# about its real thickness; the median filter brings 1.5 mm sensor noise well under 2 mm
MAX_HEIGHT = 0.15  # heights are clipped here: a crumpled heap higher than this is rare
MIN_GARMENT_PIXELS = 150  # at 224 x 224 (~4 mm pixels): a garment is thousands; fewer is noise


class DepthError(ValueError):
    """A depth image that cannot be used (wrong shape or type, no valid pixels, no garment)."""


@dataclass(frozen=True)
class CropTransform:
    """Model pixel (u, v) -> source pixel: (u + 0.5) / scale - 0.5 + x0 (likewise v with y0)."""

    x0: float
    y0: float
    scale: float

    def to_source(self, uv: np.ndarray) -> np.ndarray:
        uv = np.asarray(uv, float)
        return (uv + 0.5) / self.scale - 0.5 + np.array([self.x0, self.y0])

    def to_model(self, uv: np.ndarray) -> np.ndarray:
        uv = np.asarray(uv, float)
        return (uv - np.array([self.x0, self.y0]) + 0.5) * self.scale - 0.5

    def intrinsics(self, fx: float, fy: float, cx: float, cy: float) -> tuple[float, float, float, float]:
        """The pinhole intrinsics of the model's input image, given the source image's."""
        s = self.scale
        return fx * s, fy * s, (cx - self.x0 + 0.5) * s - 0.5, (cy - self.y0 + 0.5) * s - 0.5


@dataclass
class Prepared:
    input: np.ndarray  # (S, S) float32, the network input
    height: np.ndarray  # (S, S) float32 metres above the table, holes filled
    mask: np.ndarray  # (S, S) bool garment pixels
    transform: CropTransform
    plane: np.ndarray  # (a, b, c) of 1/z = a*u + b*v + c in model pixels


def validate_depth(depth: np.ndarray) -> np.ndarray:
    """Checks shared by every entry point; returns float64 metres with missing pixels as 0."""
    depth = np.asarray(depth)
    if depth.ndim == 3 and depth.shape[-1] == 1:
        depth = depth[..., 0]
    if depth.ndim != 2:
        raise DepthError(f"a depth image is 2-D (H, W); got shape {depth.shape}")
    if not (np.issubdtype(depth.dtype, np.floating) or np.issubdtype(depth.dtype, np.integer)):
        raise DepthError(f"depth must be numeric (metres), got dtype {depth.dtype}")
    if min(depth.shape) < 32:
        raise DepthError(f"depth image {depth.shape[1]}x{depth.shape[0]} is too small (under 32 px)")
    depth = depth.astype(np.float64)
    if not np.isfinite(depth).all():
        raise DepthError("depth contains NaN or infinite values; encode missing pixels as 0")
    if (depth < 0).any():
        raise DepthError("depth has negative values; expected metres in front of the camera")
    valid = depth > 0
    if valid.mean() < 0.05:
        raise DepthError("depth image is (almost) all zeros: no valid pixels")
    if np.median(depth[valid]) > 20.0:
        raise DepthError(
            "depth values look like millimetres (median over 20): pass metres, or a 16-bit PNG "
            "with --depth-scale"
        )
    return depth


def crop_to_square(
    depth: np.ndarray, size: int, metres_per_pixel: float | None = None, fx: float | None = None
) -> tuple[np.ndarray, CropTransform]:
    """Centre square crop resized to ``size`` (nearest neighbour: depth must not blend across edges
    or with missing zeros). With ``fx`` and the training pixel size, the crop covers the same table
    area as a training image, so garments appear at the size the network learnt."""
    import cv2

    height, width = depth.shape
    side = min(height, width)
    if fx is not None and metres_per_pixel is not None:
        z = float(np.percentile(depth[depth > 0], 90))  # the table, mostly: garments lie above it
        side = int(round(min(side, size * metres_per_pixel * fx / z)))
    x0, y0 = (width - side) // 2, (height - side) // 2
    crop = depth[y0 : y0 + side, x0 : x0 + side]
    if side != size:
        crop = cv2.resize(crop, (size, size), interpolation=cv2.INTER_NEAREST)
    return crop, CropTransform(float(x0), float(y0), size / side)


def fit_table_plane(
    depth: np.ndarray, iterations: int = 64, samples: int = 2000, seed: int = 0
) -> np.ndarray:
    """RANSAC on inverse depth, then mode-seeking refits. Returns (a, b, c) with 1/z = a*u + b*v + c.

    Least-squares refits on the inliers walk a hypothesis to its cluster's density mode (removing the
    bias of a plane drawn through noisy points). The table lies under everything, and a flat garment
    covering most of the view is a well-supported plane only millimetres above it, so the fit then
    looks for a deeper plane among the points below it and takes it when it has real support.

    Seeded: the same depth gives the same plane, bit for bit that of the first, slower version of this
    function (kept as the reference in tests/test_perception_latency.py): the speed comes from in-place
    arithmetic and no copies of the sampled points. The refits stay SVD least squares: the 3 x 3 normal
    equations are cheaper but move the plane by ~1e-14, enough to change the float32 rounding of a few
    heights, and so the network's input.
    """
    rng = np.random.default_rng(seed)
    vs, us = np.nonzero(depth > 0)
    if us.size < 50:
        raise DepthError("too few valid depth pixels to find the table")
    pick = rng.choice(us.size, size=min(samples, us.size), replace=False)
    u, v = us[pick].astype(float), vs[pick].astype(float)
    z = depth[vs[pick], us[pick]]
    design = np.stack([u, v, np.ones_like(u)], axis=1)
    inverse = 1.0 / z
    tolerance = 0.0015  # metres: half the 3 mm of a cloth lying flat, so it is not taken for table

    centre = np.array([depth.shape[1] / 2, depth.shape[0] / 2, 1.0])

    def plane_depth(planes: np.ndarray, rows: np.ndarray | None = None) -> np.ndarray:
        """Depth of the plane(s) at the sampled points (all, or `rows`): (N,) or (N, P)."""
        out = (design if rows is None else design[rows]) @ planes.T
        np.maximum(out, 1e-6, out=out)
        return np.divide(1.0, out, out=out)

    def hypotheses(among: np.ndarray) -> np.ndarray:
        triples = among[rng.integers(0, among.size, size=(iterations, 3))]
        matrices = design[triples]
        good = np.abs(np.linalg.det(matrices)) > 1e-9
        return np.linalg.solve(matrices[good], inverse[triples[good]][..., None])[..., 0]  # (P, 3)

    def support(planes: np.ndarray, among: np.ndarray | None = None) -> np.ndarray:
        residual = plane_depth(planes, among)
        residual -= (z if among is None else z[among])[:, None]
        np.abs(residual, out=residual)
        return np.count_nonzero(residual < tolerance, axis=0)

    def centre_depth(plane: np.ndarray) -> float:
        return float(1.0 / max(plane @ centre, 1e-6))

    def mode_seek(plane: np.ndarray) -> np.ndarray:
        # A narrow window (+-0.75 mm): a wider one straddles the table and a cloth 3 mm above it and
        # drifts toward the larger of the two, or settles on a tilted compromise.
        window = tolerance / 2
        for _ in range(12):
            inliers = np.abs(plane_depth(plane) - z) < window
            if np.count_nonzero(inliers) < 3:
                break
            refit = np.linalg.lstsq(design[inliers], inverse[inliers], rcond=None)[0]
            if np.abs(refit - plane).max() <= 1e-9:
                break
            plane = refit
        return plane

    planes = hypotheses(np.arange(z.size))
    if len(planes) == 0:
        raise DepthError("could not fit a table plane to the depth image")
    counts = support(planes)
    best = int(counts.max())
    plane = mode_seek(planes[np.argmax(counts)])
    for _ in range(3):  # a deeper plane with real support is the table under a flat garment
        deeper = np.nonzero(z > plane_depth(plane) + tolerance)[0]
        if deeper.size < 0.1 * z.size:
            break
        planes = hypotheses(deeper)
        if len(planes) == 0:
            break
        # Support among the deeper points only: counted over all, a plane tilted through the garment wins.
        candidate = mode_seek(planes[np.argmax(support(planes, deeper))])
        if (
            centre_depth(candidate) < centre_depth(plane) + tolerance
            or support(candidate[None])[0] < 0.15 * best
        ):
            break
        plane = candidate
    return plane


@lru_cache(maxsize=8)
def _pixel_grid(shape: tuple[int, int]) -> tuple[np.ndarray, np.ndarray]:
    """(v, u) float pixel coordinates of an image of `shape` (read-only, cached: every frame of a
    camera has the same shape)."""
    vs, us = np.mgrid[0 : shape[0], 0 : shape[1]].astype(float)
    vs.flags.writeable = False
    us.flags.writeable = False
    return vs, us


def table_depth(plane: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    vs, us = _pixel_grid((int(shape[0]), int(shape[1])))
    return 1.0 / np.maximum(plane[0] * us + plane[1] * vs + plane[2], 1e-6)


def encode_height(height: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """The network input. The 0.5 offset makes the silhouette of a flat, millimetres-thin garment as
    salient as its folds."""
    return np.where(mask, 0.5 + 10.0 * np.clip(height, 0.0, MAX_HEIGHT), 0.0).astype(np.float32)


def prepare_depth(
    depth: np.ndarray,
    size: int = 224,
    plane: np.ndarray | None = None,
    metres_per_pixel: float | None = None,
    fx: float | None = None,
    checked: bool = False,
) -> Prepared:
    """The whole pipeline. ``plane`` skips RANSAC when the table is known (it is in simulation, but
    training uses RANSAC too unless told otherwise, to match detection)."""
    import cv2

    depth = depth if checked else validate_depth(depth)
    crop, transform = crop_to_square(depth, size, metres_per_pixel, fx)
    if plane is None:
        plane = fit_table_plane(crop)
    missing = crop <= 0
    height = np.where(missing, 0.0, table_depth(plane, crop.shape) - crop).astype(np.float32)
    if missing.any():
        # Inpainting from the surrounding heights closes dropout holes and edge shadows.
        height = cv2.inpaint(height, missing.astype(np.uint8), 3, cv2.INPAINT_TELEA)
    height = cv2.medianBlur(height, 3)
    mask = height > MIN_GARMENT_HEIGHT
    mask = cv2.morphologyEx(mask.astype(np.uint8), cv2.MORPH_OPEN, np.ones((3, 3), np.uint8)) > 0
    count, labels, stats, _ = cv2.connectedComponentsWithStats(mask.astype(np.uint8), connectivity=8)
    keep = stats[:, cv2.CC_STAT_AREA] >= 30  # components of 30 pixels or more
    keep[0] = False  # label 0: the background
    mask = keep[labels]
    if mask.sum() < MIN_GARMENT_PIXELS:
        raise DepthError(
            "no garment found: nothing stands more than "
            f"{MIN_GARMENT_HEIGHT * 1000:.0f} mm above the table plane"
        )
    return Prepared(encode_height(height, mask), height, mask, transform, plane)
