"""Keypoint labels under mirroring and, for towels, under rotation.

The ontology names left/right/top/bottom as seen in the image with the garment's opening at the top,
and a towel's by image position. So a mirrored garment (seen flipped over) swaps left and right, and a
towel turned by 90 degrees renames its corners; the labels must follow, or the heatmap channels would
be asked for contradictory things.
"""

from __future__ import annotations

import numpy as np

from clasp_cli.garments.ontology import DESCRIPTORS

_TOWEL_CORNERS = ("top left", "top right", "bottom right", "bottom left")  # clockwise in the image
_TOWEL_EDGES = {
    frozenset(("top left", "top right")): "top middle",
    frozenset(("top right", "bottom right")): "right middle",
    frozenset(("bottom right", "bottom left")): "bottom middle",
    frozenset(("bottom left", "top left")): "left middle",
}
# World directions of the corner labels (x right, y up = toward the image top).
_CORNER_DIRECTION = {
    "top left": (-1.0, 1.0),
    "top right": (1.0, 1.0),
    "bottom right": (1.0, -1.0),
    "bottom left": (-1.0, -1.0),
}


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
    any mirroring), perm[i] = the descriptor that keypoint i is called by image position: the one of
    the 8 symmetries of the corner square that best matches the corners to their directions."""
    names = DESCRIPTORS["towel"]
    corners = [names.index(c) for c in _TOWEL_CORNERS]
    centre = posed_xy[corners].mean(axis=0)
    best, best_score = None, -np.inf
    for flip in (False, True):
        for shift in range(4):
            assign = {}
            for k, index in enumerate(corners):
                target = ((-k if flip else k) + shift) % 4
                assign[index] = _TOWEL_CORNERS[target]
            score = sum(
                float(np.dot(posed_xy[i] - centre, _CORNER_DIRECTION[label])) for i, label in assign.items()
            )
            if score > best_score:
                best, best_score = assign, score
    perm = np.arange(len(names))
    for index, label in best.items():
        perm[index] = names.index(label)
    for edge, middle in _TOWEL_EDGES.items():
        a, b = (names.index(c) for c in edge)
        perm[names.index(middle)] = names.index(_TOWEL_EDGES[frozenset((names[perm[a]], names[perm[b]]))])
    return perm


def apply_permutation(values: np.ndarray, perm: np.ndarray) -> np.ndarray:
    """Reorder per-keypoint values (K, ...) so that row perm[i] holds original keypoint i's value."""
    out = np.empty_like(values)
    out[perm] = values
    return out
