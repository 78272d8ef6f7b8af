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

import numpy as np

MIN_GARMENT_HEIGHT = 0.004  # metres above the table: thinner is table (sensor noise is 1-3 mm)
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
    depth: np.ndarray, iterations: int = 64, samples: int = 3000, seed: int = 0
) -> np.ndarray:
    """RANSAC on inverse depth; prefers the deepest well-supported plane (the table, not the top of a
    flat garment lying on it). Returns (a, b, c) with 1/z = a*u + b*v + c."""
    rng = np.random.default_rng(seed)
    vs, us = np.nonzero(depth > 0)
    if us.size < 50:
        raise DepthError("too few valid depth pixels to find the table")
    pick = rng.choice(us.size, size=min(samples, us.size), replace=False)
    u, v = us[pick].astype(float), vs[pick].astype(float)
    z = depth[vs[pick], us[pick]]
    design = np.stack([u, v, np.ones_like(u)], axis=1)
    inverse = 1.0 / z
    tolerance = 0.003  # metres

    def inliers(plane: np.ndarray, among: np.ndarray) -> np.ndarray:
        z_plane = 1.0 / np.clip(design[among] @ plane, 1e-6, None)
        return np.abs(z_plane - z[among]) < tolerance

    def ransac(among: np.ndarray) -> np.ndarray | None:
        if among.size < 30:
            return None
        triples = rng.integers(0, among.size, size=(iterations, 3))
        best, best_count = None, -1
        for triple in triples:
            idx = among[triple]
            try:
                plane = np.linalg.solve(design[idx], inverse[idx])
            except np.linalg.LinAlgError:
                continue
            count = int(inliers(plane, among).sum())
            if count > best_count:
                best, best_count = plane, count
        if best is None:
            return None
        sel = among[inliers(best, among)]
        return np.linalg.lstsq(design[sel], inverse[sel], rcond=None)[0]

    everything = np.arange(z.size)
    plane = ransac(everything)
    if plane is None:
        raise DepthError("could not fit a table plane to the depth image")
    for _ in range(3):  # a flat garment is a plane too: look for a deeper, still well-supported one
        z_plane = 1.0 / np.clip(design @ plane, 1e-6, None)
        deeper = np.nonzero(z > z_plane + tolerance)[0]
        if deeper.size < 0.1 * z.size:
            break
        candidate = ransac(deeper)
        if candidate is None or inliers(candidate, everything).sum() < 0.1 * z.size:
            break
        plane = candidate
    return plane


def table_depth(plane: np.ndarray, shape: tuple[int, int]) -> np.ndarray:
    vs, us = np.mgrid[0 : shape[0], 0 : shape[1]].astype(float)
    return 1.0 / np.clip(plane[0] * us + plane[1] * vs + plane[2], 1e-6, None)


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
    keep = [i for i in range(1, count) if stats[i, cv2.CC_STAT_AREA] >= 30]
    mask = np.isin(labels, keep)
    if mask.sum() < MIN_GARMENT_PIXELS:
        raise DepthError(
            "no garment found: nothing stands more than "
            f"{MIN_GARMENT_HEIGHT * 1000:.0f} mm above the table plane"
        )
    return Prepared(encode_height(height, mask), height, mask, transform, plane)
