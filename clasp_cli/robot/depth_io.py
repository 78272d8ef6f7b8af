"""Reading a real depth frame: `.npy` in metres, or a 16-bit PNG in millimetres (what RealSense, Azure
Kinect and ROS `depth_image_proc` write). Pixels without a return (0, NaN, inf) are marked invalid."""

from __future__ import annotations

from pathlib import Path

import numpy as np

MAX_DEPTH_M = 10.0  # beyond any tabletop camera: larger values are a unit mistake (mm read as m)


class DepthFrameError(ValueError):
    """A depth frame that cannot be used; the message says which file and why, and what it should be."""


def load_depth(path: str | Path) -> np.ndarray:
    """(H, W) float depth in metres; NaN where the camera had no return."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".npy":
        try:
            depth = np.load(path, allow_pickle=False)  # never unpickle a file: it could run code
        except (OSError, ValueError) as exc:
            raise DepthFrameError(f"{path}: not a NumPy .npy array ({str(exc).splitlines()[0]})") from None
        if depth.dtype.kind != "f":
            raise DepthFrameError(
                f"{path}: holds {depth.dtype} values; a .npy frame is float metres (integer mm go in "
                "a 16-bit PNG)"
            )
        depth = depth.astype(float)
    elif suffix == ".png":
        import cv2

        raw = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
        if raw is None:
            raise DepthFrameError(f"{path}: not a readable PNG")
        channels = 1 if raw.ndim == 2 else raw.shape[2]
        if raw.dtype != np.uint16 or raw.ndim != 2:
            raise DepthFrameError(
                f"{path}: a {raw.dtype} image with {channels} channel(s); a depth PNG has one 16-bit "
                "channel in millimetres"
            )
        depth = raw.astype(float) / 1000.0
    else:
        raise DepthFrameError(
            f"{path}: unknown depth format {suffix or '(no suffix)'!r}: use .npy (metres) or .png (16-bit mm)"
        )
    return check_depth(depth, str(path))


def check_depth(depth: np.ndarray, where: str = "depth frame") -> np.ndarray:
    if depth.ndim != 2 or min(depth.shape) < 8:
        raise DepthFrameError(f"{where}: shape {depth.shape}; a depth frame is one (H, W) image")
    depth = np.where(np.isfinite(depth) & (depth > 0), depth, np.nan)
    valid = np.isfinite(depth)
    if valid.mean() < 0.2:
        raise DepthFrameError(f"{where}: only {valid.mean():.0%} of the pixels have depth")
    if np.nanmax(depth) > MAX_DEPTH_M:
        raise DepthFrameError(
            f"{where}: depth up to {np.nanmax(depth):.1f} m; a .npy frame is metres, a PNG millimetres"
        )
    return depth
