"""Keypoint labels under mirroring and, for towels, under rotation.

The ontology names left/right/top/bottom as seen in the image with the garment's opening at the top,
and a towel's by image position. So a mirrored garment (seen flipped over) swaps left and right, and a
towel turned by 90 degrees renames its corners; the labels must follow, or the heatmap channels would
be asked for contradictory things.
"""

from __future__ import annotations

import numpy as np

from clasp_cli.garments.naming import towel_renaming
from clasp_cli.garments.ontology import DESCRIPTORS


def mirrored_name(name: str) -> str:
    """'left sleeve' <-> 'right sleeve'; names without a side stay."""
    if "left" in name:
        return name.replace("left", "right")
    if "right" in name:
        return name.replace("right", "left")
    return name


def mirror_permutation(category: str) -> np.ndarray:
    """perm[i] = the descriptor index that original descriptor i is called after mirroring."""
    names = DESCRIPTORS[category]
    return np.array([names.index(mirrored_name(n)) for n in names])


def towel_permutation(posed_xy: np.ndarray) -> np.ndarray:
    """For a towel's 9 keypoints at their posed flat positions (9, 2) (world x/y, after rotation and
    any mirroring), perm[i] = the descriptor that keypoint i is called by image position (the same
    renaming the simulator's oracle applies, clasp_cli/garments/naming.py)."""
    names = DESCRIPTORS["towel"]
    renaming = towel_renaming({name: posed_xy[i] for i, name in enumerate(names)})
    return np.array([names.index(renaming[name]) for name in names])


def apply_permutation(values: np.ndarray, perm: np.ndarray) -> np.ndarray:
    """Reorder per-keypoint values (K, ...) so that row perm[i] holds original keypoint i's value."""
    out = np.empty_like(values)
    out[perm] = values
    return out
