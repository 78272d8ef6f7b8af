"""Procedural garment meshes, addressed by (category, variant index), with their keypoint vertices.

Each category has NUM_VARIANTS instances; the shape parameters of an instance are drawn from a numpy
Generator seeded by (category, variant), so an instance is the same on every machine and every run.
Train/test split: every fifth instance (variant % 5 == 4) is a test instance, the "unseen objects" of
the benchmark; the other four fifths are for training and the seen-object tasks.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from clasp_cli.garments.ontology import CARDS, CATEGORIES, DESCRIPTORS, closest_garment
from clasp_cli.garments.triangulate import triangulate_outline

NUM_VARIANTS = 50
TEST_EVERY = 5  # variant % TEST_EVERY == TEST_EVERY - 1 -> test split
# Node spacing in metres. Chosen by measurement (docs/sim.md): at 25 mm a garment has 300-600 nodes and
# steps at 80-180 steps/s on the floor; 17 mm costs about twice as much for little visible difference.
DEFAULT_SPACING = 0.025
MIN_SPACING, MAX_SPACING = 0.008, 0.06


class GarmentError(ValueError):
    """An unknown category, a variant out of range or an unusable resolution; the message says which."""


@dataclass(frozen=True, eq=False)
class GarmentMesh:
    """A single-layer garment lying flat in its canonical pose (z = 0, centred, opening toward +y)."""

    category: str
    variant: int
    split: str  # "train" or "test"
    vertices: np.ndarray  # (N, 3) float64, metres
    faces: np.ndarray  # (F, 3) int64, counter-clockwise seen from above
    keypoint_vertices: dict[str, int]  # descriptor -> vertex index, in ontology order
    params: dict[str, float] = field(default_factory=dict)  # the shape parameters of this instance
    spacing: float = DEFAULT_SPACING  # target node spacing, metres

    @property
    def num_nodes(self) -> int:
        return len(self.vertices)

    @property
    def area(self) -> float:
        """Flat area in square metres."""
        p = self.vertices[self.faces]
        return float(0.5 * np.abs(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])[:, 2]).sum())

    def keypoint_positions(self, node_positions: np.ndarray) -> dict[str, np.ndarray]:
        """3-D position of every descriptor given the simulated node positions (N, 3)."""
        nodes = np.asarray(node_positions, dtype=float)
        return {name: nodes[index].copy() for name, index in self.keypoint_vertices.items()}

    def to_obj(self, vertices: np.ndarray | None = None) -> str:
        """Wavefront OBJ text (vertices only, no texture coordinates: PyBullet then keeps node order)."""
        v = self.vertices if vertices is None else np.asarray(vertices, dtype=float)
        lines = [f"v {x:.9f} {y:.9f} {z:.9f}" for x, y, z in v]
        lines += [f"f {a + 1} {b + 1} {c + 1}" for a, b, c in self.faces]
        return "\n".join(lines) + "\n"


def check_category(category: str) -> str:
    """The category itself when known, else a GarmentError with a did-you-mean hint."""
    if category in CATEGORIES:
        return category
    hint = closest_garment(category)
    suggestion = f" (did you mean {hint!r}?)" if hint else ""
    raise GarmentError(f"unknown garment {category!r}{suggestion}; expected one of {', '.join(CATEGORIES)}")


def garment_split(category: str, variant: int) -> str:
    """'test' for the unseen instances (every fifth), 'train' for the others."""
    _check_variant(check_category(category), variant)
    return "test" if variant % TEST_EVERY == TEST_EVERY - 1 else "train"


def variants(category: str, split: str | None = None) -> list[int]:
    """Variant indices of a category, all of them or those of one split ('train' or 'test')."""
    check_category(category)
    if split not in (None, "train", "test"):
        raise GarmentError(f"unknown split {split!r}; expected 'train' or 'test'")
    every = range(NUM_VARIANTS)
    return [v for v in every if split is None or garment_split(category, v) == split]


def _check_variant(category: str, variant: int) -> None:
    if not isinstance(variant, (int, np.integer)) or not 0 <= variant < NUM_VARIANTS:
        raise GarmentError(f"variant {variant!r} of {category} is out of range: use 0 to {NUM_VARIANTS - 1}")


def make_garment(category: str, variant: int, resolution: float = DEFAULT_SPACING) -> GarmentMesh:
    """The mesh of one garment instance; `resolution` is the target node spacing in metres.

    Deterministic in (category, variant, resolution). Returns a fresh object each call (the arrays may be
    modified by the caller without affecting later calls).
    """
    category = check_category(category)
    _check_variant(category, variant)
    if not MIN_SPACING <= float(resolution) <= MAX_SPACING:
        raise GarmentError(
            f"resolution {resolution!r} m is out of range: "
            f"use a node spacing from {MIN_SPACING} to {MAX_SPACING} m"
        )
    mesh = _build(category, int(variant), float(resolution))
    return GarmentMesh(
        category=mesh.category,
        variant=mesh.variant,
        split=mesh.split,
        vertices=mesh.vertices.copy(),
        faces=mesh.faces.copy(),
        keypoint_vertices=dict(mesh.keypoint_vertices),
        params=dict(mesh.params),
        spacing=mesh.spacing,
    )


def draw_outline(category: str, variant: int):
    """The flat pattern outline of one instance: the card's pattern drawn with the instance's seed."""
    card = CARDS[check_category(category)]
    _check_variant(category, variant)
    return card.pattern(np.random.default_rng([card.mesh_seed, int(variant)]))


@lru_cache(maxsize=64)
def _build(category: str, variant: int, spacing: float) -> GarmentMesh:
    outline = draw_outline(category, variant)
    interior = np.array([outline.keypoints[name] for name in outline.interior], dtype=float).reshape(-1, 2)
    xy, faces, corner_index, interior_index = triangulate_outline(outline.polygon, interior, spacing)
    corner_of = {tuple(np.round(p, 12)): int(i) for p, i in zip(outline.polygon, corner_index, strict=True)}
    inner_of = dict(zip(outline.interior, (int(i) for i in interior_index), strict=True))
    keypoints = {}
    for name in DESCRIPTORS[category]:
        if name in inner_of:
            keypoints[name] = inner_of[name]
        else:
            keypoints[name] = corner_of[tuple(np.round(outline.keypoints[name], 12))]
    vertices = np.concatenate([xy, np.zeros((len(xy), 1))], axis=1)
    return GarmentMesh(
        category=category,
        variant=variant,
        split=garment_split(category, variant),
        vertices=vertices,
        faces=faces,
        keypoint_vertices=keypoints,
        params=dict(outline.params),
        spacing=spacing,
    )
