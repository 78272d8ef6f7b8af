"""The garment's flat size, estimated from observations: what lay-out motions and coverage refer to.

A real robot does not know the instance's flat size; it knows the category's typical layout (the mean
layout of clasp_cli/garments/derived.py) and what its camera has seen. Each observation with
enough visible keypoints gives an affine fit of the nominal layout to them; the fit's stretch along the
garment's two axes says how large the garment is, when the garment lies flat: so only fits with a small
residual whose outline the observed footprint fills count, and the estimate is their mean; before any
fit is accepted it is the category's typical size. The reference area for the coverage estimate is that
layout's outline area times the category's ratio of garment area to keypoint-outline area (measured on
the train meshes; tests/test_loop.py checks it).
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
# Detected keypoints only: how many may be dropped as misplaced, keeping at least MIN_INLIERS. Replayed on
# the audited looks of 390 flattening cycles (PyBullet and MuJoCo, seed 1): looks of a flat garment read
# as not flat 68 -> 43 and 67 -> 44 times, looks of a garment not flat read as flat 4 -> 4 and 0 -> 0.
MAX_OUTLIERS = 2
MIN_INLIERS = 7


def _polygon_area(xy: np.ndarray) -> float:
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * abs(float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


@dataclass
class FlatEstimate:
    garment: str
    scale: np.ndarray = field(default_factory=lambda: np.full(2, PRIOR_SCALE))  # per garment axis
    fits: int = 0  # observations whose fit was accepted
    _fitted: list = field(default_factory=list, repr=False)

    def __post_init__(self) -> None:
        from clasp_cli.garments.derived import mean_layout, outline_order

        template = mean_layout(self.garment)
        self._names = list(template)
        self._nominal = np.array([template[n] for n in self._names])  # metres, x right, y down
        self._outline = np.array([template[n] for n in outline_order(self.garment)])

    def update(self, observation: Observation) -> None:
        seen = [n for n in observation.visible() if n in observation.points and n in self._names]
        if len(seen) < MIN_POINTS:
            return
        kps = observation.keypoints.keypoints
        detected = any(kps[n].score is not None for n in seen if n in kps)
        # Ground truth is exact, so a large residual means the garment is not flat. Detected keypoints
        # are not: up to MAX_OUTLIERS of them may be misplaced on a flat garment, and each refit drops the
        # one farthest off while at least MIN_INLIERS remain.
        for _ in range(MAX_OUTLIERS + 1 if detected else 1):
            fit = self._fit(observation, seen)
            if fit is None:
                return
            scale, residual, size, off = fit
            if size <= 0:
                return
            if residual <= MAX_FIT_RESIDUAL * size:
                break
            if not detected or len(seen) <= max(MIN_INLIERS, MIN_POINTS):
                return
            seen = [n for i, n in enumerate(seen) if i != int(np.argmax(off))]
        else:
            return
        fitted_area = _polygon_area(self._outline * np.clip(scale, *SCALE_RANGE)) * area_factor(self.garment)
        fill = observation.covered_area() / fitted_area if fitted_area > 0 else 0.0
        if not FILL_RANGE[0] <= fill <= FILL_RANGE[1]:
            return
        scale = np.clip(scale, *SCALE_RANGE)
        # The mean of the good fits: it replaces the prior at the first one. Not their maximum: a garment
        # laid out by a drag lies a little stretched, and the maximum ratchets up with every such look.
        self._fitted.append(scale)
        self.scale = np.mean(self._fitted, axis=0)
        self.fits += 1

    def _fit(self, observation: Observation, seen: list[str]):
        """Affine fit of the nominal layout to the `seen` keypoints: per-axis scale, RMS residual, the
        fitted size, and each keypoint's distance off the fit (None where the points are degenerate)."""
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
        return scale, float(np.sqrt(np.mean(off**2))), size, off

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
