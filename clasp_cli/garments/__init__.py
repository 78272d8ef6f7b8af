"""Garment categories, their semantic keypoint descriptors, and (in submodules) procedural meshes."""

from clasp_cli.garments.ontology import (
    CATEGORIES,
    DESCRIPTORS,
    canonical_descriptor,
    canonical_garment,
    closest_descriptor,
)

__all__ = ["CATEGORIES", "DESCRIPTORS", "canonical_descriptor", "canonical_garment", "closest_descriptor"]
