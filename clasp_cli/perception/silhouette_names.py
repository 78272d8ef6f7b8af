"""Keypoints of a flat garment checked against its silhouette: the outline fitted to the mask names them.

The network places keypoints well but, away from the poses it was trained on, names some wrongly or puts
one off the garment. A garment lying flat shows its pattern's outline, and the category's outline fitted
to the mask (silhouette.py; every outline keypoint is a vertex of it, the centre lies inside) says where
each named keypoint lies, whatever the garment's turn. So, on a look whose mask a train outline fits at
FLAT_IOU or better and at a size of the category's (a garment folded in half or by a third fits closely
too, but only stretched out of proportion: silhouette.plausible_size), each keypoint the network puts
within AGREE_PX of the outline's same-named point is kept (the network's place is the finer one), and any
other is moved to the outline's point. A look no outline fits so (a pile, a fold) keeps the network's
keypoints untouched.

The outline is mirror-symmetric, so a garment lying face down fits it as well as face up, with left and
right swapped: the swapped naming is used where most of the network's keypoints agree with it, and more
than with the outline's own (a network that names nothing right, e.g. without the pose search on a
turned garment, does not get to swap the sides of a garment lying face up).

A towel is named by the image, not by its outline (a rectangle has no top of its own: its corners take the
names of their image directions, garments/naming.py), so its fitted rectangle's corners are named that way.
But a towel folded in half is a rectangle too, and of a plausible towel's size; its corners lie stacked
and keep the names they had before the fold (naming.py), which the image no longer shows. So a towel's
look is named by its rectangle only where it lies spread out:
- in an episode (`spread_m2`, the most table the towel has covered in it so far, 0 on its first look:
  observation.py's SpreadMemory), where its mask covers at least SPREAD_SHARE of that: folded in half it
  covers half, by a third two thirds. An episode's first look is taken as spread out where the rectangle
  fits it (a task starts from a flat towel or a pile, which no rectangle fits);
- on a look alone, where the network's four corners cover the rectangle's four, one each, within
  CORNER_MATCH of its short side. Folded, the network often puts two corners on one stacked place; but
  it also spreads its corners over a folded towel's rectangle (seen in episodes), which is why an
  episode's memory decides where there is one.

Measured on simulated task scenes, docs/perception.md ("Names from the silhouette").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

FLAT_IOU = 0.9  # the fitted outline covers the mask this well: the garment lies flat
AGREE_PX = 6.0  # network and outline within this (pixels at 224 x 224): the network's place is kept
# P(within 8 px of the truth) of a keypoint on a look the outline fits, measured on flat and rotated task
# scenes of 25 unseen garments (5 categories x 5 instances, seed 300: 440 keypoints): the network's and
# the outline's point agreeing 98.8% (346), the network's moved to the outline's 91.5% (94; the network's
# own place was right for 24% of those).
AGREED_SCORE = 0.988
MOVED_SCORE = 0.915
# A towel's network corners each this fraction of the fitted rectangle's short side from their own
# rectangle corner at most: a towel spread out, not folded (see the module's docstring)
CORNER_MATCH = 0.25
SPREAD_SHARE = 0.8  # of the episode's largest towel area: a towel this spread out is not folded


@dataclass(frozen=True)
class SilhouetteNaming:
    uv: np.ndarray  # (K, 2) the keypoints, in the channels' order
    moved: tuple[str, ...]  # the keypoints taken from the outline
    iou: float  # the outline's fit
    mirrored: bool  # left and right swapped against the outline's own naming (face down)


def mirror_name(name: str) -> str:
    """'left sleeve' <-> 'right sleeve'; names without a side stay."""
    for a, b in (("left ", "right "), ("right ", "left ")):
        if name.startswith(a):
            return b + name[len(a) :]
    return name


def name_by_silhouette(
    uv: np.ndarray,
    names: tuple[str, ...],
    mask: np.ndarray,
    metres_per_px: float,
    category: str,
    spread_m2: float | None = None,
) -> SilhouetteNaming | None:
    """The network's keypoints `uv` (K, 2; named `names`) checked against the outline fitted to `mask`
    (`metres_per_px` its true scale: the size decides too; see the module's docstring); None where no
    outline fits the mask as a flat garment. `spread_m2`: a towel's largest area in this episode so far
    (0: its first look; None: a look alone)."""
    from clasp_cli.perception.silhouette import fit_silhouette, fitted_keypoints, plausible_size

    fit = fit_silhouette(mask, metres_per_px, category)
    if fit is None or fit.iou < FLAT_IOU or not plausible_size(fit, category):
        return None
    outline = fitted_keypoints(fit, category, metres_per_px)
    if not set(names) <= set(outline):
        return None
    uv = np.asarray(uv, float)
    if category == "towel":
        if spread_m2 is None:
            spread = _corners_spread(uv, names, outline)
        else:
            spread = float(np.count_nonzero(mask)) * metres_per_px**2 >= SPREAD_SHARE * spread_m2
        return _name_towel(uv, names, outline, fit.iou) if spread else None

    def agreeing(naming: dict[str, np.ndarray]) -> int:
        return sum(np.linalg.norm(uv[i] - naming[n]) <= AGREE_PX for i, n in enumerate(names))

    mirrored_outline = {mirror_name(n): p for n, p in outline.items()}
    swapped = agreeing(mirrored_outline)
    mirrored = swapped > agreeing(outline) and 2 * swapped >= len(names)
    target = mirrored_outline if mirrored else outline
    out, moved = uv.copy(), []
    for i, name in enumerate(names):
        if np.linalg.norm(uv[i] - target[name]) > AGREE_PX:
            out[i] = target[name]
            moved.append(name)
    return SilhouetteNaming(out, tuple(moved), fit.iou, mirrored)


def _corners_spread(uv: np.ndarray, names: tuple[str, ...], outline: dict[str, np.ndarray]) -> bool:
    """Whether the network's four towel corners each lie near their own corner of the fitted rectangle
    `outline` (pixels; within CORNER_MATCH of its short side): the towel, seen alone, is spread out."""
    from itertools import permutations

    from clasp_cli.garments.naming import CORNERS

    seen = {n: uv[i] for i, n in enumerate(names)}
    if not set(CORNERS) <= set(seen):
        return False
    corners = [outline[c] for c in CORNERS]  # around the rectangle
    sides = [float(np.linalg.norm(corners[i] - corners[(i + 1) % 4])) for i in range(4)]
    farthest = min(
        max(float(np.linalg.norm(seen[c] - corners[k])) for c, k in zip(CORNERS, order, strict=True))
        for order in permutations(range(4))
    )
    return farthest <= CORNER_MATCH * min(sides)


def _name_towel(
    uv: np.ndarray, names: tuple[str, ...], outline: dict[str, np.ndarray], iou: float
) -> SilhouetteNaming:
    """A spread-out towel's keypoints from its fitted rectangle `outline` (pixels, the template's own
    names), named by their image directions as the oracle's are (garments/naming.py)."""
    from clasp_cli.garments.naming import named_by_position

    # naming.py's image directions are the world's (x right, y up): the image's v runs down
    up = {n: np.array([p[0], -p[1]]) for n, p in outline.items()}
    target = {n: np.array([p[0], -p[1]]) for n, p in named_by_position("towel", up).items()}
    out, moved = uv.copy(), []
    for i, name in enumerate(names):
        if np.linalg.norm(uv[i] - target[name]) > AGREE_PX:
            out[i] = target[name]
            moved.append(name)
    return SilhouetteNaming(out, tuple(moved), iou, mirrored=False)
