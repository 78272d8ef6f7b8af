"""Which way a garment lies in the image: an auxiliary training target for the keypoint detector.

Measured on the shipped checkpoint of the first CPU runs: the detector found keypoint *places* well
(nearest keypoint of any name 7-11 px) but named them wrongly (same-name error 72-77 px for the T-shirt,
trousers and skirt), because naming a sleeve "left" needs the garment's orientation, a global property
that per-channel heatmap losses teach slowly. So training can also ask the encoder for that orientation
directly: the rotation that best carries the category's canonical keypoint layout (opening toward the
image top) onto the frame's labelled keypoints, as a unit vector (cos, sin).

Labels are already mirror-consistent (a mirrored garment swaps its left and right names), so a proper
rotation always fits; a towel's names follow the image, so its angle stays within +-45 degrees.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from clasp_cli.garments.ontology import CATEGORIES, DESCRIPTORS
from clasp_cli.perception.channels import channel_layout, num_channels

MIN_POINTS = 3  # fewer labelled keypoints than this in view: the angle is not determined, unsupervised
_LAYOUT_VARIANT = 0  # the layout's shape barely matters: the fit uses directions from the centroid
_LAYOUT_SPACING = 0.05  # coarse mesh: only the keypoint vertices are read


@lru_cache(maxsize=1)
def canonical_layout() -> np.ndarray:
    """(C, 2) every channel's keypoint in its category's canonical flat pose, image axes (u right,
    v down), metres, centred per category."""
    from clasp_cli.garments.mesh import make_garment  # the mesh builder is only needed here

    layout = np.zeros((num_channels(), 2))
    for category, sl in channel_layout().items():
        mesh = make_garment(category, _LAYOUT_VARIANT, _LAYOUT_SPACING)
        points = mesh.keypoint_positions(mesh.vertices)
        xy = np.array([points[name][:2] for name in DESCRIPTORS[category]])
        uv = np.stack([xy[:, 0], -xy[:, 1]], axis=1)  # world +y is the image top
        layout[sl] = uv - uv.mean(axis=0)
    return layout


def fit_rotation(reference: np.ndarray, observed: np.ndarray) -> float | None:
    """Angle (radians, image axes) of the rotation that best maps ``reference`` (K, 2) onto
    ``observed`` (K, 2) after centring both (2-D Procrustes); None when it is not determined."""
    if len(reference) < MIN_POINTS:
        return None
    a = reference - reference.mean(axis=0)
    b = observed - observed.mean(axis=0)
    dot = float((a * b).sum())
    cross = float((a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]).sum())
    if abs(dot) + abs(cross) < 1e-9:
        return None
    return float(np.arctan2(cross, dot))


def orientation_targets(
    uv: np.ndarray, in_image: np.ndarray, category: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Per sample: uv (B, C, 2) labels, in_image (B, C) bool, category (B,) indices into CATEGORIES
    -> targets (B, 2) as (cos, sin) and valid (B,) bool."""
    layout, slices = canonical_layout(), channel_layout()
    targets = np.zeros((len(uv), 2), np.float32)
    valid = np.zeros(len(uv), bool)
    for i in range(len(uv)):
        sl = slices[CATEGORIES[int(category[i])]]
        seen = np.asarray(in_image[i, sl], bool)
        angle = fit_rotation(layout[sl][seen], np.asarray(uv[i, sl], float)[seen])
        if angle is not None:
            targets[i] = (np.cos(angle), np.sin(angle))
            valid[i] = True
    return targets, valid
