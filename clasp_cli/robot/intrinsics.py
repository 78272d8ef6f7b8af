"""A real camera's pinhole intrinsics: from a ROS CameraInfo YAML, or fx/fy/cx/cy given directly.

Both YAML shapes people have are read: the calibration file `camera_calibration` writes
(`image_width`, `image_height`, `camera_matrix: {rows, cols, data}`, `distortion_coefficients`) and a
`sensor_msgs/CameraInfo` message as `ros2 topic echo --once` prints it (`width`, `height`, `k: [9]`,
`d: [...]`). Distortion is not undone: a depth camera's registered depth image is already rectified,
and a non-zero distortion is reported as a warning so the user knows it was ignored.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np


class IntrinsicsError(ValueError):
    """Camera intrinsics that cannot be read; the message names the file and field."""


@dataclass(frozen=True)
class Intrinsics:
    fx: float
    fy: float
    cx: float
    cy: float
    width: int | None = None
    height: int | None = None
    distortion: tuple[float, ...] = ()

    def __post_init__(self) -> None:
        for name in ("fx", "fy"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise IntrinsicsError(f"{name} must be a positive number of pixels, got {value!r}")
        for name in ("cx", "cy"):
            if not np.isfinite(getattr(self, name)):
                raise IntrinsicsError(f"{name} must be a finite number of pixels")

    @property
    def distorted(self) -> bool:
        return any(abs(d) > 1e-9 for d in self.distortion)

    @classmethod
    def parse(cls, text: str) -> Intrinsics:
        """`fx,fy,cx,cy` (pixels), as --intrinsics takes them."""
        parts = [p for p in text.replace(" ", ",").split(",") if p]
        try:
            values = [float(p) for p in parts]
        except ValueError:
            raise IntrinsicsError(f"--intrinsics {text!r}: expected four numbers fx,fy,cx,cy") from None
        if len(values) != 4:
            raise IntrinsicsError(f"--intrinsics {text!r}: expected four numbers fx,fy,cx,cy")
        return cls(*values)

    @classmethod
    def load(cls, path: str | Path) -> Intrinsics:
        import yaml

        path = Path(path)
        try:
            data = yaml.safe_load(path.read_text(encoding="utf-8"))
        except (OSError, UnicodeDecodeError) as exc:
            raise IntrinsicsError(f"{path}: cannot read ({exc})") from None
        except yaml.YAMLError as exc:
            raise IntrinsicsError(f"{path}: not YAML ({str(exc).splitlines()[0]})") from None
        return cls.from_mapping(data, str(path))

    @classmethod
    def from_mapping(cls, data, where: str = "camera info") -> Intrinsics:
        if not isinstance(data, dict):
            raise IntrinsicsError(f"{where}: expected a mapping (a ROS CameraInfo YAML)")
        if "camera_matrix" in data:  # camera_calibration's file
            k = data["camera_matrix"]
            k = k.get("data") if isinstance(k, dict) else k
            key, width, height = "camera_matrix.data", data.get("image_width"), data.get("image_height")
            d = data.get("distortion_coefficients", {})
            d = d.get("data", []) if isinstance(d, dict) else d
        elif "k" in data or "K" in data:  # sensor_msgs/CameraInfo (ROS 2 "k", ROS 1 "K")
            key = "k" if "k" in data else "K"
            k, width, height = data[key], data.get("width"), data.get("height")
            d = data.get("d", data.get("D", []))
        elif {"fx", "fy", "cx", "cy"} <= set(data):
            k = [data["fx"], 0, data["cx"], 0, data["fy"], data["cy"], 0, 0, 1]
            key, width, height, d = "fx", data.get("width"), data.get("height"), []
        else:
            raise IntrinsicsError(
                f"{where}: no camera matrix: expected camera_matrix (camera_calibration), k (CameraInfo) or "
                "fx, fy, cx, cy"
            )
        if not (isinstance(k, list) and len(k) == 9 and all(_number(v) for v in k)):
            raise IntrinsicsError(f"{where}: {key} must be 9 numbers (the 3x3 matrix, row by row)")
        if not isinstance(d, list) or not all(_number(v) for v in d):
            raise IntrinsicsError(f"{where}: the distortion coefficients must be a list of numbers")
        for name, value in (("width", width), ("height", height)):
            if value is not None and not (isinstance(value, int) and value > 0):
                raise IntrinsicsError(f"{where}: {name} must be a positive whole number of pixels")
        try:
            return cls(float(k[0]), float(k[4]), float(k[2]), float(k[5]), width, height,
                       tuple(float(v) for v in d))  # fmt: skip
        except IntrinsicsError as exc:
            raise IntrinsicsError(f"{where}: {exc}") from None


def _number(value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and np.isfinite(value)
