"""Depth-sensor noise, so a network trained on clean renders meets real depth: Gaussian noise growing
with depth, dropped pixels (speckle and blobs), and edge noise (missing or mixed pixels at depth
discontinuities, where structured-light and time-of-flight sensors fail)."""

from __future__ import annotations

import numpy as np


def sensor_noise(depth: np.ndarray, rng: np.random.Generator, strength: float = 1.0) -> np.ndarray:
    """Noisy copy of a clean depth image (metres, 0 = no return); ``strength`` scales every effect."""
    out = depth.astype(np.float64).copy()
    valid = out > 0
    z0 = float(np.median(out[valid])) if valid.any() else 1.0
    sigma = strength * rng.uniform(0.0, 0.001)  # 1 mm at 1.2 m: a good structured-light sensor
    out[valid] += rng.normal(0.0, 1.0, size=int(valid.sum())) * sigma * (out[valid] / z0) ** 2
    height, width = out.shape
    # Edges: where depth jumps by a centimetre or more, drop or smear a random share of pixels.
    gy, gx = np.gradient(out)
    edges = np.hypot(gx, gy) > 0.01
    drop_edges = edges & (rng.random(out.shape) < strength * rng.uniform(0.0, 0.6))
    out[drop_edges] = 0.0
    # Speckle dropout.
    out[rng.random(out.shape) < strength * rng.uniform(0.0, 0.01)] = 0.0
    # A few blobs of no return (specular or dark patches).
    for _ in range(rng.poisson(strength * 1.5)):
        cy, cx = rng.uniform(0, height), rng.uniform(0, width)
        ry, rx = rng.uniform(1.5, 6.0, size=2)
        ys, xs = np.ogrid[:height, :width]
        out[((ys - cy) / ry) ** 2 + ((xs - cx) / rx) ** 2 <= 1.0] = 0.0
    return np.maximum(out, 0.0)


def to_millimetres(depth: np.ndarray) -> np.ndarray:
    """uint16 millimetres, as a real depth camera's 16-bit PNG (0 stays 'missing')."""
    return np.clip(np.round(depth * 1000.0), 0, 65535).astype(np.uint16)
