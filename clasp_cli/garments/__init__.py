"""Garment categories, their semantic keypoint descriptors, and the procedural meshes (garments.mesh)."""

from clasp_cli.garments.mesh import (
    DEFAULT_SPACING,
    NUM_VARIANTS,
    GarmentError,
    GarmentMesh,
    garment_split,
    make_garment,
    variants,
)
from clasp_cli.garments.ontology import (
    CATEGORIES,
    DESCRIPTORS,
    canonical_descriptor,
    canonical_garment,
    closest_descriptor,
)

__all__ = [
    "CATEGORIES",
    "DEFAULT_SPACING",
    "DESCRIPTORS",
    "NUM_VARIANTS",
    "GarmentError",
    "GarmentMesh",
    "canonical_descriptor",
    "canonical_garment",
    "closest_descriptor",
    "garment_split",
    "make_garment",
    "variants",
]
