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
from clasp_cli.garments.ontology import DESCRIPTORS

# Normalised positions in the garment's bounding box ([0, 1] x [0, 1], y down), scaled by NOMINAL_SIZE_M.
_NORMALISED: dict[str, dict[str, tuple[float, float]]] = {
    "towel": {
        "top left": (0.0, 0.0), "top right": (1.0, 0.0), "bottom left": (0.0, 1.0),
        "bottom right": (1.0, 1.0), "top middle": (0.5, 0.0), "bottom middle": (0.5, 1.0),
        "left middle": (0.0, 0.5), "right middle": (1.0, 0.5), "center": (0.5, 0.5),
    },
    "tshirt": {
        "collar": (0.5, 0.06), "left shoulder": (0.28, 0.0), "right shoulder": (0.72, 0.0),
        "left sleeve": (0.0, 0.3), "right sleeve": (1.0, 0.3), "left armpit": (0.28, 0.32),
        "right armpit": (0.72, 0.32), "left hem": (0.28, 1.0), "right hem": (0.72, 1.0),
        "center": (0.5, 0.55),
    },
    "trousers": {
        "left waist": (0.2, 0.0), "right waist": (0.8, 0.0), "crotch": (0.5, 0.35),
        "left leg outer": (0.0, 1.0), "left leg inner": (0.4, 1.0), "right leg outer": (1.0, 1.0),
        "right leg inner": (0.6, 1.0), "center": (0.5, 0.18),
    },
    "skirt": {
        "left waist": (0.2, 0.0), "right waist": (0.8, 0.0), "waist middle": (0.5, 0.0),
        "left hem": (0.0, 1.0), "right hem": (1.0, 1.0), "hem middle": (0.5, 1.0), "center": (0.5, 0.5),
    },
}  # fmt: skip

# Typical flat sizes (width, height) in metres: only used to turn "leave 5 cm" into a fraction when no
# keypoints give the real size.
NOMINAL_SIZE_M: dict[str, tuple[float, float]] = {
    "towel": (0.36, 0.36),
    "tshirt": (0.7, 0.65),
    "trousers": (0.55, 0.95),
    "skirt": (0.6, 0.5),
}

# The outline, clockwise in the image: the polygon that folds act on.
OUTLINE: dict[str, tuple[str, ...]] = {
    "towel": (
        "top left", "top middle", "top right", "right middle",
        "bottom right", "bottom middle", "bottom left", "left middle",
    ),
    "tshirt": (
        "left shoulder", "collar", "right shoulder", "right sleeve", "right armpit",
        "right hem", "left hem", "left armpit", "left sleeve",
    ),
    "trousers": (
        "left waist", "right waist", "right leg outer", "right leg inner", "crotch",
        "left leg inner", "left leg outer",
    ),
    "skirt": ("left waist", "waist middle", "right waist", "right hem", "hem middle", "left hem"),
}  # fmt: skip

# Edges a flattening cycle lays out: two keypoints the grippers hold apart (clasp_cli/planning/flattening.py),
# best first where the order matters (one lay-out cycle, 5 crumpled test instances each, measured: T-shirt
# shoulders 0.86 mean coverage against hem 0.80; skirt waist 0.82 against hem 0.80; trousers waist best).
# A T-shirt's sleeves are not an edge (held by the sleeves it hangs in a heap between them). A towel's
# sides are alike: the one whose ends lie farthest apart is taken.
LAY_EDGES: dict[str, tuple[tuple[str, str], ...]] = {
    "towel": (
        ("top left", "top right"), ("bottom left", "bottom right"),
        ("top left", "bottom left"), ("top right", "bottom right"),
    ),
    "tshirt": (("left shoulder", "right shoulder"), ("left hem", "right hem")),
    "trousers": (("left waist", "right waist"), ("left leg outer", "right leg outer")),
    "skirt": (("left waist", "right waist"), ("left hem", "right hem")),
}  # fmt: skip
LAY_EDGES_RANKED: frozenset[str] = frozenset({"tshirt", "trousers", "skirt"})

# Parts that stick out of the body (sleeves): fractions such as "a third" are measured on the body.
APPENDAGES: dict[str, tuple[str, ...]] = {"tshirt": ("left sleeve", "right sleeve")}

# The garment's top (opening) and bottom keypoints, which orient its own frame.
_TOP: dict[str, tuple[str, ...]] = {
    "towel": ("top left", "top middle", "top right"),
    "tshirt": ("left shoulder", "collar", "right shoulder"),
    "trousers": ("left waist", "right waist"),
    "skirt": ("left waist", "waist middle", "right waist"),
}
_BOTTOM: dict[str, tuple[str, ...]] = {
    "towel": ("bottom left", "bottom middle", "bottom right"),
    "tshirt": ("left hem", "right hem"),
    "trousers": ("left leg outer", "left leg inner", "right leg inner", "right leg outer"),
    "skirt": ("left hem", "hem middle", "right hem"),
}


def normalised_position(garment: str, name: str) -> np.ndarray:
    """The nominal position of a keypoint in the garment's unit bounding box."""
    return np.array(_NORMALISED[garment][name], dtype=float)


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
        width, height = NOMINAL_SIZE_M[garment]
        points = {name: np.array([x * width, y * height]) for name, (x, y) in _NORMALISED[garment].items()}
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
        down = self._mean(_BOTTOM[self.garment]) - self._mean(_TOP[self.garment])
        return y if float(np.dot(y, down)) >= 0 else -y

    def direction(self, motion: tuple[int, int]) -> np.ndarray:
        """A motion in garment terms ((1, 0) = toward the right, (0, -1) = toward the top) in this frame."""
        return _unit(motion[0] * self.x_axis() + motion[1] * self.y_axis())

    def outline(self) -> list[str]:
        return list(OUTLINE[self.garment])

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
