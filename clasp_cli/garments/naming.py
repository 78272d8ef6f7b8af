"""Descriptor names that depend on where the garment lies, not only on which vertex they are.

The ontology names a towel's corners and edge middles by image position (a square has no top of its own),
while every other garment names them in its canonical pose (opening toward the image top). So a towel
turned by 90 degrees must be renamed: its mesh vertex bound to "top left" may now lie at the top right.
The renaming picks, of the 8 symmetries of the corner square, the one that best matches each corner to
its image direction (image top = world +y, image left = world -x), and carries the edge middles along.

Once the towel is folded its corners are stacked, and their image directions no longer say which corner
is which: after two folds the best-scoring symmetry was a different one, and a third fold grasped the
wrong edge (issue 12). So names are kept: given the renaming used before, a towel whose corners are not
spread out (the closest two nearer than STACKED_RATIO of the flat towel's diagonal) keeps it. Folding
does not rename a corner; turning the flat towel does. The flat diagonal is the reference, not the
current farthest corners: folded twice, all four corners lie within 3 cm of one another, and against
their own spread the closest pair (1 cm of 3.1) looked apart; a landscape towel (v29) was then renamed
by a quarter turn and its third fold grasped "right middle" for "top middle" (fold error 11.4%).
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


# A flat towel's closest corners (a short side) are 0.45 of its diagonal at aspect 0.5, 0.71 when square;
# folded in half they lie on each other (about 0)
STACKED_RATIO = 0.3


def _corner_gaps(points: dict[str, np.ndarray]) -> list[float]:
    xy = np.array([np.asarray(points[name], dtype=float)[:2] for name in CORNERS])
    return [float(np.linalg.norm(xy[i] - xy[j])) for i in range(4) for j in range(i + 1, 4)]


def flat_diagonal(points: dict[str, np.ndarray]) -> float:
    """The towel's diagonal in `points`, its flat (rest) keypoints: the farthest two corners."""
    return max(_corner_gaps(points))


def corners_stacked(points: dict[str, np.ndarray], diagonal: float | None = None) -> bool:
    """Whether some corners lie (nearly) on others: the towel is folded, its pose ambiguous. `diagonal`:
    the flat towel's (flat_diagonal); without it, the farthest two corners now stand in for it, which
    misses a towel folded into a pile with all four corners close together."""
    gaps = _corner_gaps(points)
    reference = diagonal if diagonal is not None else max(gaps)
    return min(gaps) < STACKED_RATIO * max(reference, 1e-9)


def towel_renaming(
    points: dict[str, np.ndarray],
    previous: dict[str, str] | None = None,
    diagonal: float | None = None,
) -> dict[str, str]:
    """Mesh-bound towel descriptor -> the descriptor its current (x, y) position calls it; `previous`
    (the renaming used before) is kept while the corners are stacked (judged against `diagonal`, the
    flat towel's, where given)."""
    if previous is not None and corners_stacked(points, diagonal):
        return dict(previous)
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


def named_by_position(
    category: str, points: dict[str, np.ndarray], renaming: dict[str, str] | None = None
) -> dict[str, np.ndarray]:
    """The keypoints under the names the ontology gives them in this pose, in ontology order; a given
    `renaming` (towel_renaming's) is used as it is.

    Only the towel's names depend on the pose; other categories come back unchanged.
    """
    if category != "towel" or not all(c in points for c in CORNERS):
        return dict(points)
    renaming = renaming if renaming is not None else towel_renaming(points)
    renamed = {renaming.get(name, name): value for name, value in points.items()}
    return {name: renamed[name] for name in DESCRIPTORS["towel"] if name in renamed}
