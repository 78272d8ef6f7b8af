"""Cheap geometric deformations of a garment mesh's vertices (N, 3), in metres, table at z = 0.

Physics gives the most realistic cloth but runs at about 60-100 steps/s here; these closed-form
deformations cost well under a millisecond and are where the dataset's variety comes from:
folds (rotation of the vertices on one side of a line about that line, stacked by a layer thickness),
wrinkle height fields, lateral crumpling, and rigid pose (which for a top-down camera is free).
"""

from __future__ import annotations

import numpy as np

LAYER = 0.006  # metres between stacked cloth layers (two of the simulator's 3 mm collision margins)


def fold(vertices: np.ndarray, point: np.ndarray, direction: np.ndarray, angle: float) -> np.ndarray:
    """Fold the vertices left of the line (point, direction) over it by ``angle`` (pi = flat fold).

    The moving side turns about a hinge raised by half the current stack height plus a layer, so a
    complete fold lies on top of everything already on the table.
    """
    out = vertices.copy()
    direction = direction / np.linalg.norm(direction)
    normal = np.array([-direction[1], direction[0]])
    rel = vertices[:, :2] - point
    d = rel @ normal
    moving = d > 0
    if not moving.any():
        return out
    z_lo, z_hi = float(vertices[:, 2].min()), float(vertices[:, 2].max())
    hinge_z = 0.5 * (z_lo + z_hi + LAYER)
    c, s = np.cos(angle), np.sin(angle)
    dm, zm = d[moving], vertices[moving, 2] - hinge_z
    d_new = c * dm - s * zm
    z_new = s * dm + c * zm + hinge_z
    along = rel[moving] @ direction
    out[moving, :2] = point + np.outer(along, direction) + np.outer(d_new, normal)
    out[moving, 2] = np.maximum(z_new, 0.0)
    return out


def random_fold_line(vertices: np.ndarray, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A line through the garment: through a random point near the centre, in a random direction,
    biased toward the garment's principal axes (how people fold)."""
    xy = vertices[:, :2]
    centre = xy.mean(axis=0)
    spread = xy.std(axis=0)
    point = centre + rng.normal(0.0, 0.35, size=2) * spread
    if rng.random() < 0.6:
        base = rng.choice([0.0, np.pi / 2, np.pi / 4, -np.pi / 4])
        theta = base + rng.normal(0.0, 0.1)
    else:
        theta = rng.uniform(0.0, np.pi)
    if rng.random() < 0.5:
        theta += np.pi  # which side moves
    return point, np.array([np.cos(theta), np.sin(theta)])


class WrinkleField:
    """A smooth random height field: a few plane waves and Gaussian bumps, non-negative (cloth rests
    on the table, it does not sink into it). Evaluated at any (x, y); ``phase`` lets it drift."""

    def __init__(self, rng: np.random.Generator, amplitude: float, waves: int = 4, bumps: int = 3):
        self.amplitude = amplitude
        self.k = rng.uniform(2 * np.pi / 0.25, 2 * np.pi / 0.06, size=waves)  # 6-25 cm wavelengths
        angles = rng.uniform(0, np.pi, size=waves)
        self.dirs = np.stack([np.cos(angles), np.sin(angles)], axis=1)
        self.phases = rng.uniform(0, 2 * np.pi, size=waves)
        self.weights = rng.dirichlet(np.ones(waves))
        self.bump_centres = rng.normal(0.0, 0.12, size=(bumps, 2))
        self.bump_sigma = rng.uniform(0.03, 0.08, size=bumps)
        self.bump_height = rng.uniform(0.0, 1.0, size=bumps)

    def __call__(self, xy: np.ndarray, phase: float = 0.0) -> np.ndarray:
        waves = np.cos(xy @ self.dirs.T * self.k + self.phases + phase)  # (N, waves)
        field = 0.5 + 0.5 * (waves @ self.weights)
        r2 = ((xy[:, None, :] - self.bump_centres[None]) ** 2).sum(-1)
        field += (self.bump_height * np.exp(-r2 / (2 * self.bump_sigma**2))).sum(-1)
        return self.amplitude * field


def wrinkle(vertices: np.ndarray, field: WrinkleField, strength: float, phase: float = 0.0) -> np.ndarray:
    out = vertices.copy()
    out[:, 2] += strength * field(vertices[:, :2], phase)
    return out


def crumple(
    vertices: np.ndarray, rng_field: WrinkleField, amount: float, centre: np.ndarray | None = None
) -> np.ndarray:
    """Pull the cloth toward a centre by up to ``amount`` (0 = flat, 0.6 = a loose heap) and raise it
    where it bunches up: a drop-and-crumple state without simulating it."""
    out = vertices.copy()
    xy = vertices[:, :2]
    centre = xy.mean(axis=0) if centre is None else centre
    field = rng_field(xy) / max(rng_field.amplitude, 1e-9)  # ~[0, 2]
    shrink = 1.0 - amount * (0.6 + 0.2 * field)
    out[:, :2] = centre + (xy - centre) * shrink[:, None]
    radius = np.linalg.norm(xy - centre, axis=1)
    out[:, 2] += amount * (0.05 * field + 0.08 * np.exp(-(radius**2) / (2 * 0.12**2)))
    return out


def rigid(
    vertices: np.ndarray, angle: float, translation: np.ndarray, scale: np.ndarray | None = None
) -> np.ndarray:
    """Rotate about the origin by ``angle``, scale x/y (shape/size augmentation), translate."""
    out = vertices.copy()
    xy = vertices[:, :2] * (scale if scale is not None else 1.0)
    c, s = np.cos(angle), np.sin(angle)
    out[:, :2] = xy @ np.array([[c, s], [-s, c]]) + translation
    return out


def mirror_x(vertices: np.ndarray) -> np.ndarray:
    """Mirror image in x: the garment seen flipped over (for a top-down depth camera, nearly the same
    picture as turning it face down), which swaps its left and right."""
    out = vertices.copy()
    out[:, 0] = -out[:, 0]
    return out
