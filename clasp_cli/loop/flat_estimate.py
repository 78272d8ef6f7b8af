"""The garment's flat size, estimated from observations: what lay-out motions and coverage refer to.

A real robot does not know the instance's flat size; it knows its categories (clasp_cli/garments/
derived.py: the mean keypoint layout and the train outlines) and what its camera has seen. A look tells
the size only when the garment lies flat in it, and how that is judged depends on the keypoints:

- exact keypoints (ground truth, or a detector that gives no scores): an affine fit of the nominal
  layout to them; its stretch along the garment's two axes is the size, and only fits with a small
  residual whose outline the observed footprint fills count;
- detected keypoints (with scores): a detector misnames keypoints, and a layout fit to misnamed ones
  was rejected on most looks at a flat garment, so the silhouette decides instead
  (clasp_cli/perception/silhouette.py): the category's train outlines fitted to the depth mask, a fit
  as good as SILHOUETTE_IOU within the category's range of sizes.

The estimate is the mean of the accepted looks' sizes; before any it is the category's typical size. The
reference area for the coverage estimate is that layout's outline area times the category's ratio of
garment area to keypoint-outline area (measured on the train meshes; tests/test_loop.py checks it).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from clasp_cli.garments.derived import area_factor
from clasp_cli.observation import Observation

PRIOR_SCALE = 1.0  # of the nominal size, before any good fit: variants run 0.65-1.3 of it per axis
SCALE_RANGE = (0.5, 1.6)
MAX_FIT_RESIDUAL = 0.05  # RMS residual of an accepted fit over the fitted size: flat 0-4.8%, piles 6-45%
MIN_POINTS = 4
# A fit is of a flat garment only if the observed footprint fills the fitted outline: within these
# bounds of the fitted area (flat train meshes: 0.9-1.1 of it; a pile whose keypoints bunch into a
# plausible small layout covers more than that layout could, a folded one less).
FILL_RANGE = (0.8, 1.2)
# Detected keypoints: a look sizes the garment when the category's outline fits its silhouette to this
# intersection over union (within the category's sizes). Replayed on the 183 looks of 43 flattening
# episodes with the detector (PyBullet, seeds 3 and 5; benchmarks/silhouette_screen.py): looks of a flat
# garment (true coverage >= 0.9) read as not flat 51 -> 9 of 97 at 0.9 with rigid outlines, the others
# read as flat 4 -> 7 of 86; with the card's limbs turned (a sleeve along the body) 0.88 read 6 of 97 and
# 7 of 86 (0.9: 9 and 6; 0.85: 3 and 12).
SILHOUETTE_IOU = 0.88
# ... and it may end the flattening (`looks_flat`) from this IoU on. Rigid outlines: of the same looks
# whose estimate reached the target, 0.88 held back 6 of the 88 at a flat garment and 4 of the 7 at one
# not flat (0.9: 13 and 4); at seed 1 it turned 5 stops on the typical size at 0.85-0.90 into more cycles.
# With limbs and sizing at 0.88: 2 of 91 and 4 of 7 (0.85: 1 and 0).
LOOKS_FLAT_IOU = 0.88


def _polygon_area(xy: np.ndarray) -> float:
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


@dataclass
class FlatEstimate:
    garment: str
    scale: np.ndarray = field(default_factory=lambda: np.full(2, PRIOR_SCALE))  # per garment axis
    fits: int = 0  # observations whose fit was accepted
    # The last look's silhouette: its fit's IoU, and whether it showed the garment flat (None: exact
    # keypoints, whose layout fit sizes the garment but is not asked whether it lies flat).
    silhouette_iou: float | None = None
    looks_flat: bool | None = None
    _fitted: list = field(default_factory=list, repr=False)

    def __post_init__(self) -> None:
        from clasp_cli.garments.derived import mean_layout, outline_order

        template = mean_layout(self.garment)
        self._names = list(template)
        self._nominal = np.array([template[n] for n in self._names])  # metres, x right, y down
        self._outline = np.array([template[n] for n in outline_order(self.garment)])

    def update(self, observation: Observation) -> None:
        """Read `observation`: its size if it shows the garment flat, and (detected keypoints) whether it
        does, in `looks_flat`, until the next update."""
        kps = observation.keypoints.keypoints
        if any(kp.score is not None for kp in kps.values()):
            self._update_from_silhouette(observation)
        else:
            self._update_from_keypoints(observation)

    def _accept(self, scale: np.ndarray) -> None:
        # The mean of the good fits: it replaces the prior at the first one. Not their maximum: a garment
        # laid out by a drag lies a little stretched, and the maximum ratchets up with every such look.
        self._fitted.append(np.clip(scale, *SCALE_RANGE))
        self.scale = np.mean(self._fitted, axis=0)
        self.fits += 1

    def _update_from_silhouette(self, observation: Observation) -> None:
        from clasp_cli.perception.silhouette import fit_silhouette, plausible_size, relative_size

        fit = fit_silhouette(observation.mask, observation.metres_per_px, self.garment)
        self.silhouette_iou = None if fit is None else fit.iou
        self.looks_flat = False
        if fit is None or fit.iou < min(SILHOUETTE_IOU, LOOKS_FLAT_IOU):
            return
        if not plausible_size(fit, self.garment):
            return
        self.looks_flat = fit.iou >= LOOKS_FLAT_IOU
        if fit.iou >= SILHOUETTE_IOU:
            # the garment's size along each axis, in the same terms as a layout fit's stretch
            self._accept(relative_size(fit, self.garment))

    def _update_from_keypoints(self, observation: Observation) -> None:
        seen = [n for n in observation.visible() if n in observation.points and n in self._names]
        if len(seen) < MIN_POINTS:
            return
        # The keypoints are exact, so a large residual means the garment is not flat.
        fit = self._fit(observation, seen)
        if fit is None:
            return
        scale, residual, size = fit
        if size <= 0 or residual > MAX_FIT_RESIDUAL * size:
            return
        fitted_area = _polygon_area(self._outline * np.clip(scale, *SCALE_RANGE)) * area_factor(self.garment)
        fill = observation.covered_area() / fitted_area if fitted_area > 0 else 0.0
        if FILL_RANGE[0] <= fill <= FILL_RANGE[1]:
            self._accept(scale)

    def _fit(self, observation: Observation, seen: list[str]):
        """Affine fit of the nominal layout to the `seen` keypoints: per-axis scale, RMS residual and the
        fitted size (None where the points are degenerate)."""
        src = np.array([self._nominal[self._names.index(n)] for n in seen])
        dst = np.array([np.asarray(observation.points[n], float)[:2] for n in seen])
        design = np.hstack([src, np.ones((len(src), 1))])
        coeffs, _, rank, _ = np.linalg.lstsq(design, dst, rcond=None)
        if rank < 3:
            return None
        linear = coeffs[:2]  # rows: images of the nominal x and y unit vectors
        scale = np.linalg.norm(linear, axis=1)
        size = float(np.mean(scale * np.ptp(self._nominal, axis=0)))
        off = np.linalg.norm(design @ coeffs - dst, axis=1)
        return scale, float(np.sqrt(np.mean(off**2))), size

    def layout(self) -> dict[str, np.ndarray]:
        """Estimated flat keypoint positions (m, garment frame: x right, y down)."""
        return {n: p * self.scale for n, p in zip(self._names, self._nominal, strict=True)}

    def reference_area(self) -> float:
        """The estimated flat area (m^2): the scaled outline's area times the category's area factor.

        Not the largest area seen: with that as the reference, every cycle that spreads the garment
        further would read as fully flat, and the loop would stop at once."""
        return _polygon_area(self._outline * self.scale) * area_factor(self.garment)

    def coverage(self, observation: Observation) -> float:
        """Estimated coverage: the observed garment area over the reference area."""
        reference = self.reference_area()
        return observation.covered_area() / reference if reference > 0 else 0.0
