"""Descriptor names that depend on where the garment lies, not only on which vertex they are.

The ontology names a towel's corners and edge middles by image position (a square has no top of its own),
while every other garment names them in its canonical pose (opening toward the image top). So a towel
turned by 90 degrees must be renamed: its mesh vertex bound to "top left" may now lie at the top right.
The renaming picks, of the 8 symmetries of the corner square, the one that best matches each corner to
its image direction (image top = world +y, image left = world -x), and carries the edge middles along.
"""

from __future__ import annotations

import numpy as np

from clasp_cli.garments.ontology import DESCRIPTORS

CORNERS: tuple[str, ...] = ("top left", "top right", "bottom right", "bottom left")  # around the square
_DIRECTION = {
    "top left": (-1.0, 1.0),
    "top right": (1.0, 1.0),
    "bottom right": (1.0, -1.0),
    "bottom left": (-1.0, -1.0),
}
_MIDDLE = {
    frozenset(("top left", "top right")): "top middle",
    frozenset(("top right", "bottom right")): "right middle",
    frozenset(("bottom right", "bottom left")): "bottom middle",
    frozenset(("bottom left", "top left")): "left middle",
}


def towel_renaming(points: dict[str, np.ndarray]) -> dict[str, str]:
    """Mesh-bound towel descriptor -> the descriptor its current (x, y) position calls it."""
    xy = {name: np.asarray(points[name], dtype=float)[:2] for name in CORNERS}
    centre = np.mean(list(xy.values()), axis=0)
    best: dict[str, str] = {}
    best_score = -np.inf
    for flip in (False, True):
        for shift in range(4):
            assign = {c: CORNERS[((-k if flip else k) + shift) % 4] for k, c in enumerate(CORNERS)}
            score = sum(float(np.dot(xy[c] - centre, _DIRECTION[assign[c]])) for c in CORNERS)
            if score > best_score + 1e-12:  # ties keep the earlier (identity first) symmetry
                best, best_score = assign, score
    renaming = dict(best)
    for edge, middle in _MIDDLE.items():
        a, b = tuple(edge)
        renaming[middle] = _MIDDLE[frozenset((best[a], best[b]))]
    renaming["center"] = "center"
    return renaming


def named_by_position(category: str, points: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The keypoints under the names the ontology gives them in this pose, in ontology order.

    Only the towel's names depend on the pose; other categories come back unchanged.
    """
    if category != "towel" or not all(c in points for c in CORNERS):
        return dict(points)
    renaming = towel_renaming(points)
    renamed = {renaming.get(name, name): value for name, value in points.items()}
    return {name: renamed[name] for name in DESCRIPTORS["towel"] if name in renamed}
