"""Naming keypoints under any in-plane pose: try the garment's four axis-aligned turns, keep the one whose
keypoints fit the category's canonical layout best.

The network finds keypoint *places* well in any pose but names them from the orientation it was mostly
trained on (canonical: opening toward the image top). So the input is turned so that the garment mask's
principal axis lies along an image axis, the network runs on the four quarter turns of that (one batch),
each candidate is turned back, and the candidate whose keypoints a similarity transform (rotation, scale,
shift; no mirror) of the canonical layout fits with the smallest residual wins. The residual is returned
as a confidence: a large one means no turn looked like the garment. Measured in docs/perception.md
("Pose search").
"""

from __future__ import annotations

import numpy as np

TURNS = 4  # quarter turns tried around the principal-axis alignment
# Garments whose names follow the image, not the garment: a towel's "top left" is the corner at the
# image's top left whatever its yaw (a square has no opening to name it by), so turning the input renames
# its corners; these are detected as they lie (measured: towel on rotated scenes 12.1 px as it lies,
# 60.3 px through the search, docs/perception.md).
IMAGE_NAMED: tuple[str, ...] = ("towel",)


def principal_angle_deg(mask: np.ndarray) -> float:
    """Angle (degrees, image axes: x right, y down) of the mask's major axis, or 0 for an empty mask."""
    ys, xs = np.nonzero(mask)
    if len(xs) < 3:
        return 0.0
    pts = np.stack([xs, ys], axis=1).astype(float)
    pts -= pts.mean(axis=0)
    cov = pts.T @ pts / len(pts)
    values, vectors = np.linalg.eigh(cov)
    major = vectors[:, int(np.argmax(values))]
    return float(np.degrees(np.arctan2(major[1], major[0])))


def turn_matrices(angle_deg: float, size: int) -> list[tuple[np.ndarray, np.ndarray]]:
    """(forward, inverse) 2x3 affine maps of the TURNS rotations about the image centre: forward takes
    the input to the turned image, inverse takes turned-image pixels back to the input."""
    import cv2

    centre = ((size - 1) / 2.0, (size - 1) / 2.0)
    out = []
    for k in range(TURNS):
        forward = cv2.getRotationMatrix2D(centre, angle_deg + 90.0 * k, 1.0)
        out.append((forward, cv2.invertAffineTransform(forward)))
    return out


def turn_clip(clip: np.ndarray, forward: np.ndarray) -> np.ndarray:
    """(T, S, S) network inputs turned by `forward` (nearest: the table stays exactly 0)."""
    import cv2

    size = clip.shape[-1]
    return np.stack(
        [cv2.warpAffine(f, forward, (size, size), flags=cv2.INTER_NEAREST, borderValue=0.0) for f in clip]
    ).astype(clip.dtype)


def apply_affine(points: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """(N, 2) points through a 2x3 affine map."""
    return points @ matrix[:, :2].T + matrix[:, 2]


def layout_residual(reference: np.ndarray, observed: np.ndarray) -> float:
    """How badly the best similarity transform (rotation, scale, shift; no mirror) of `reference` (K, 2)
    fits `observed` (K, 2): RMS residual over the RMS spread of `observed` (0 perfect, ~1 no fit)."""
    a = reference - reference.mean(axis=0)
    b = observed - observed.mean(axis=0)
    norm_a = float((a * a).sum())
    spread = float((b * b).sum())
    if norm_a < 1e-12 or spread < 1e-12:
        return float("inf")
    dot = float((a * b).sum())
    cross = float((a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]).sum())
    scale = np.hypot(dot, cross) / norm_a
    theta = np.arctan2(cross, dot)
    rotation = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    fitted = scale * a @ rotation.T
    return float(np.sqrt(((b - fitted) ** 2).sum() / spread))
