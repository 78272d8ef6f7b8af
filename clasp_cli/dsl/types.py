"""Field types shared by the DSL's models."""

from __future__ import annotations

from typing import Annotated

from pydantic import AfterValidator

from clasp_cli.garments.ontology import CATEGORIES, canonical_garment


def _canonical_garment(value: str) -> str:
    canonical = canonical_garment(value)
    if canonical is None:
        raise ValueError(f"unknown garment {value!r}; expected one of {', '.join(CATEGORIES)}")
    return canonical


# A garment category: aliases accepted on input ("T-shirt", "pants"), stored canonical ("tshirt").
GarmentName = Annotated[str, AfterValidator(_canonical_garment)]
