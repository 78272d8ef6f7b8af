"""Where each keypoint of a flat garment lies: the frame every plan geometry is computed in.

Without keypoints the planner uses a nominal layout (a typical flat garment, in metres, image axes: x to
the right, y down, the opening toward the image top). With detected keypoints it uses their pixel
positions; keypoints the detector did not report are estimated by an affine fit of the nominal layout to
the detected ones, so that the geometry (fold lines, mirror images) still has every point.

A plan may only *name* the usable keypoints (all of them without detection, the visible ones with it);
hidden ones still take part in the geometry.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clasp_cli.dsl.keypoints import KeypointSet
from clasp_cli.garments import derived
from clasp_cli.garments.ontology import DESCRIPTORS, card

# The outline is derived from the card's pattern (clasp_cli/garments/derived.py); the nominal layout is
# the card's drawing, and the planning choices (lay-out edges, appendages, top and bottom) are card facts.


def outline_order(garment: str) -> tuple[str, ...]:
    """The outline keypoints, clockwise in the image: the polygon that folds act on."""
    return derived.outline_order(garment)


def lay_edges(garment: str) -> tuple[tuple[str, str], ...]:
    """Edges a flattening cycle lays out: two keypoints the grippers hold apart, best first where
    `lay_edges_ranked` (clasp_cli/planning/flattening.py)."""
    return card(garment).lay_edges


def lay_edges_ranked(garment: str) -> bool:
    return card(garment).lay_edges_ranked


def appendages(garment: str) -> tuple[str, ...]:
    """Parts that stick out of the body (sleeves): fractions such as "a third" are measured on the body."""
    return card(garment).appendages


def normalised_position(garment: str, name: str) -> np.ndarray:
    """The nominal position of a keypoint in the garment's unit bounding box."""
    return np.array(card(garment).drawing[name], dtype=float)


def _unit(vector: np.ndarray) -> np.ndarray:
    norm = float(np.linalg.norm(vector))
    return vector / norm if norm > 1e-12 else vector


@dataclass
class Layout:
    """Keypoint positions of one garment in one frame, and which keypoints a plan may name."""

    garment: str
    points: dict[str, np.ndarray]  # every descriptor of the garment
    usable: tuple[str, ...]  # the descriptors a plan may name, in ontology order
    metres_per_unit: float  # frame units -> metres
    source: str  # "nominal" or "keypoints"

    @classmethod
    def nominal(cls, garment: str) -> Layout:
        width, height = card(garment).drawing_size_m
        unit = card(garment).drawing
        points = {name: np.array([x * width, y * height]) for name, (x, y) in unit.items()}
        return cls(garment, points, DESCRIPTORS[garment], 1.0, "nominal")

    @classmethod
    def from_keypoints(cls, keypoints: KeypointSet, camera_width_m: float = 0.9) -> Layout:
        """Pixel positions of the detected keypoints; undetected ones estimated from the nominal layout."""
        garment = keypoints.garment
        known = {name: np.array([kp.u, kp.v], dtype=float) for name, kp in keypoints.keypoints.items()}
        nominal = cls.nominal(garment).points
        points = dict(known)
        missing = [name for name in DESCRIPTORS[garment] if name not in known]
        if missing:
            transform = _fit_affine([nominal[n] for n in known], [known[n] for n in known])
            for name in missing:
                points[name] = transform(nominal[name])
        metres_per_pixel = camera_width_m / float(keypoints.image_size[0])
        return cls(garment, points, tuple(keypoints.visible_names()), metres_per_pixel, "keypoints")

    # --- the garment's own frame -----------------------------------------------------------------
    def _mean(self, names: tuple[str, ...]) -> np.ndarray:
        return np.mean([self.points[n] for n in names], axis=0)

    def x_axis(self) -> np.ndarray:
        """The garment's left-to-right direction in this frame (image +x when it lies upright)."""
        names = DESCRIPTORS[self.garment]
        left = tuple(n for n in names if "left" in n.split())
        right = tuple(n for n in names if "right" in n.split())
        axis = _unit(self._mean(right) - self._mean(left))
        return axis if np.linalg.norm(axis) > 0 else np.array([1.0, 0.0])

    def y_axis(self) -> np.ndarray:
        """The garment's top-to-bottom direction (perpendicular to x_axis, toward its bottom)."""
        x = self.x_axis()
        y = np.array([-x[1], x[0]])
        down = self._mean(card(self.garment).bottom) - self._mean(card(self.garment).top)
        return y if float(np.dot(y, down)) >= 0 else -y

    def direction(self, motion: tuple[int, int]) -> np.ndarray:
        """A motion in garment terms ((1, 0) = toward the right, (0, -1) = toward the top) in this frame."""
        return _unit(motion[0] * self.x_axis() + motion[1] * self.y_axis())

    def outline(self) -> list[str]:
        return list(derived.outline_order(self.garment))

    def size(self) -> float:
        """A length scale of the garment in frame units (mean side of its bounding box)."""
        xs = np.array(list(self.points.values()))
        extent = xs.max(axis=0) - xs.min(axis=0)
        return float(np.mean(extent))

    def normalised(self, point: np.ndarray) -> np.ndarray:
        """A frame point in the garment's own unit box (x right, y down), for comparing garments."""
        origin = np.min(np.array(list(self.points.values())), axis=0)
        x, y = self.x_axis(), self.y_axis()
        rel = np.array(
            [[float(np.dot(p - origin, x)), float(np.dot(p - origin, y))] for p in self.points.values()]
        )
        low, high = rel.min(axis=0), rel.max(axis=0)
        q = np.array([float(np.dot(point - origin, x)), float(np.dot(point - origin, y))])
        return (q - low) / np.where(high - low > 1e-9, high - low, 1.0)


def _fit_affine(src: list[np.ndarray], dst: list[np.ndarray]):
    """A map nominal -> pixels from point pairs: affine with 3+ points, similarity with 2, shift with 1."""
    n = len(src)
    if n == 0:
        return lambda p: p * 224.0  # nothing detected: a nominal garment filling the image
    a, b = np.array(src), np.array(dst)
    if n >= 3:
        design = np.hstack([a, np.ones((n, 1))])
        coeffs, _, rank, _ = np.linalg.lstsq(design, b, rcond=None)
        if rank == 3:
            return lambda p: np.append(p, 1.0) @ coeffs
    if n >= 2 and np.linalg.norm(a[1] - a[0]) > 1e-9:
        # Similarity from the first two points: complex-number ratio gives scale and rotation.
        za, zb = complex(*(a[1] - a[0])), complex(*(b[1] - b[0]))
        k = zb / za

        def similarity(p: np.ndarray) -> np.ndarray:
            z = complex(*(p - a[0])) * k
            return b[0] + np.array([z.real, z.imag])

        return similarity
    return lambda p: p - a[0] + b[0]
