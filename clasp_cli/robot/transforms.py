"""Rigid transforms (4x4 homogeneous matrices) and the YAML forms people write them in.

A transform `T_a_b` maps points in frame b to frame a: p_a = T_a_b @ p_b. Quaternions are (x, y, z, w),
ROS's order. Accepted forms (`Pose` in workspace files, `--camera-to-base` on the command line):
  {translation: [x, y, z], rotation: [qx, qy, qz, qw]}    a ROS geometry_msgs/Transform
  {translation: [x, y, z], rpy_deg: [roll, pitch, yaw]}   fixed-axis roll, pitch, yaw in degrees
  {matrix: [[...4], [...4], [...4], [...4]]}                row-major
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np


class TransformError(ValueError):
    """A transform that is not a rigid motion; the message says what is wrong."""


def quaternion_matrix(q: Sequence[float]) -> np.ndarray:
    """(x, y, z, w) -> 3x3 rotation; the quaternion is normalised (a non-unit one is refused when far)."""
    x, y, z, w = (float(v) for v in q)
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if not math.isfinite(n) or abs(n - 1.0) > 1e-3:
        raise TransformError(f"the rotation quaternion (x, y, z, w) must have length 1, it has {n:.6g}")
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def matrix_quaternion(r: np.ndarray) -> tuple[float, float, float, float]:
    """3x3 rotation -> (x, y, z, w) with w >= 0 (Shepperd's method: stable for every rotation)."""
    m = np.asarray(r, dtype=float)
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * math.sqrt(trace + 1.0)
        q = ((m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s, 0.25 * s)
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = (0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s, (m[2, 1] - m[1, 2]) / s)
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = ((m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s, (m[0, 2] - m[2, 0]) / s)
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = ((m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s, (m[1, 0] - m[0, 1]) / s)
    if q[3] < 0:
        q = tuple(-v for v in q)
    return tuple(float(v) + 0.0 for v in q)  # type: ignore[return-value]


def rpy_matrix(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Fixed-axis roll (x), pitch (y), yaw (z), radians: R = Rz(yaw) Ry(pitch) Rx(roll), as URDF."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))  # fmt: skip
    return np.array(
        [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ]
    )


def yaw_matrix(yaw_rad: float) -> np.ndarray:
    return rpy_matrix(0.0, 0.0, yaw_rad)


def make_transform(rotation: np.ndarray, translation: Sequence[float]) -> np.ndarray:
    t = np.eye(4)
    t[:3, :3] = np.asarray(rotation, dtype=float)
    t[:3, 3] = np.asarray(translation, dtype=float)
    return t


def check_rigid(t: np.ndarray, what: str = "transform") -> np.ndarray:
    """`t` as a float 4x4 rigid motion, or TransformError saying why not."""
    m = np.asarray(t, dtype=float)
    if m.shape != (4, 4) or not np.all(np.isfinite(m)):
        raise TransformError(f"the {what} must be a 4x4 matrix of finite numbers")
    if not np.allclose(m[3], [0, 0, 0, 1], atol=1e-9):
        raise TransformError(f"the {what}'s last row must be 0 0 0 1")
    r = m[:3, :3]
    if not np.allclose(r @ r.T, np.eye(3), atol=1e-4) or np.linalg.det(r) < 0:
        raise TransformError(f"the {what}'s 3x3 part is not a rotation (orthonormal, determinant +1)")
    return m


def invert(t: np.ndarray) -> np.ndarray:
    """The inverse of a rigid motion (exact: transpose the rotation)."""
    r, p = t[:3, :3], t[:3, 3]
    return make_transform(r.T, -r.T @ p)


def apply(t: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Map points (..., 3) through `t`."""
    p = np.asarray(points, dtype=float)
    return p @ t[:3, :3].T + t[:3, 3]
