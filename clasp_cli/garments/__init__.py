"""Garment categories, their semantic keypoint descriptors, and the procedural meshes (garments.mesh).

Names are loaded on first use (PEP 562): the ontology is plain data, and `clasp validate` reaching it must
not import numpy with the meshes (it made validate 3-4x slower to start than its light libraries).
"""

from __future__ import annotations

from clasp_cli.lazy import lazy_getattr

_EXPORTS = {
    "DEFAULT_SPACING": "mesh",
    "NUM_VARIANTS": "mesh",
    "GarmentError": "mesh",
    "GarmentMesh": "mesh",
    "garment_split": "mesh",
    "make_garment": "mesh",
    "variants": "mesh",
    "CATEGORIES": "ontology",
    "DESCRIPTORS": "ontology",
    "canonical_descriptor": "ontology",
    "canonical_garment": "ontology",
    "closest_descriptor": "ontology",
}

__all__ = sorted(_EXPORTS)


__getattr__ = lazy_getattr(__name__, _EXPORTS)
