"""The garment ontology: four categories, each with a fixed, ordered list of semantic keypoint descriptors.

The order is the detector's heatmap channel order, so never reorder a list: append instead.
Convention: left/right/top/bottom are as seen in the top-down camera image with the garment's opening
(collar, waist) toward the image top; for a towel, by image position.
"""

from __future__ import annotations

import difflib
import re

DESCRIPTORS: dict[str, tuple[str, ...]] = {
    "towel": (
        "top left", "top right", "bottom left", "bottom right",
        "top middle", "bottom middle", "left middle", "right middle", "center",
    ),
    "tshirt": (
        "collar", "left shoulder", "right shoulder", "left sleeve", "right sleeve",
        "left armpit", "right armpit", "left hem", "right hem", "center",
    ),
    "trousers": (
        "left waist", "right waist", "crotch", "left leg outer", "left leg inner",
        "right leg outer", "right leg inner", "center",
    ),
    "skirt": (
        "left waist", "right waist", "waist middle", "left hem", "right hem", "hem middle", "center",
    ),
}  # fmt: skip

CATEGORIES: tuple[str, ...] = tuple(DESCRIPTORS)

# Input spellings people (and LLMs) use for categories; keys are normalised (see _normalise).
GARMENT_ALIASES: dict[str, str] = {
    "towel": "towel", "towels": "towel", "cloth": "towel", "napkin": "towel", "rag": "towel",
    "washcloth": "towel", "wash cloth": "towel", "dishcloth": "towel", "dish cloth": "towel",
    "dish towel": "towel", "tea towel": "towel", "hand towel": "towel", "bath towel": "towel",
    "face cloth": "towel", "facecloth": "towel", "kitchen towel": "towel", "serviette": "towel",
    "flannel": "towel", "duster": "towel",
    "tshirt": "tshirt", "t shirt": "tshirt", "tee": "tshirt", "tee shirt": "tshirt", "shirt": "tshirt",
    "t shirts": "tshirt", "tshirts": "tshirt", "tees": "tshirt", "polo": "tshirt", "polo shirt": "tshirt",
    "undershirt": "tshirt", "jersey": "tshirt",
    "trousers": "trousers", "trouser": "trousers", "pants": "trousers", "pant": "trousers",
    "jeans": "trousers", "slacks": "trousers", "chinos": "trousers", "sweatpants": "trousers",
    "joggers": "trousers", "khakis": "trousers", "denims": "trousers", "pair of pants": "trousers",
    "pair of trousers": "trousers", "pair of jeans": "trousers",
    "skirt": "skirt", "skirts": "skirt", "miniskirt": "skirt", "mini skirt": "skirt", "maxi skirt": "skirt",
    "midi skirt": "skirt", "pencil skirt": "skirt",
}  # fmt: skip

# Descriptor synonyms per category (normalised spelling -> canonical descriptor).
DESCRIPTOR_ALIASES: dict[str, dict[str, str]] = {
    "towel": {
        "upper left": "top left", "top left corner": "top left", "upper right": "top right",
        "top right corner": "top right", "lower left": "bottom left", "bottom left corner": "bottom left",
        "lower right": "bottom right", "bottom right corner": "bottom right", "top center": "top middle",
        "bottom center": "bottom middle", "left center": "left middle", "right center": "right middle",
        "centre": "center", "middle": "center",
    },
    "tshirt": {
        "left cuff": "left sleeve", "right cuff": "right sleeve", "neck": "collar", "neckline": "collar",
        "left bottom": "left hem", "right bottom": "right hem", "centre": "center", "middle": "center",
        "left underarm": "left armpit", "right underarm": "right armpit",
    },
    "trousers": {
        "left hip": "left waist", "right hip": "right waist", "left cuff": "left leg outer",
        "right cuff": "right leg outer", "centre": "center", "middle": "center",
    },
    "skirt": {"centre": "center", "middle": "center", "waist center": "waist middle",
              "hem center": "hem middle"},
}  # fmt: skip


def _normalise(text: str) -> str:
    """Lower-case, hyphens/underscores as spaces, single spaces: 'T-Shirt' -> 't shirt'."""
    return re.sub(r"\s+", " ", re.sub(r"[-_]", " ", text.strip().lower()))


def canonical_garment(name: str) -> str | None:
    """The canonical category for a spelling ("T-shirt" -> "tshirt"), or None when unknown."""
    return GARMENT_ALIASES.get(_normalise(name))


def canonical_descriptor(garment: str, name: str) -> str | None:
    """The canonical descriptor of ``garment`` for a spelling, or None when it is not one."""
    key = _normalise(name)
    if key in DESCRIPTORS[garment]:
        return key
    return DESCRIPTOR_ALIASES.get(garment, {}).get(key)


def closest_descriptor(garment: str, name: str) -> str | None:
    """The descriptor of ``garment`` closest in spelling to ``name`` (for 'did you mean' hints)."""
    matches = difflib.get_close_matches(_normalise(name), DESCRIPTORS[garment], n=1, cutoff=0.5)
    return matches[0] if matches else None


def closest_garment(name: str) -> str | None:
    matches = difflib.get_close_matches(_normalise(name), list(GARMENT_ALIASES), n=1, cutoff=0.5)
    return GARMENT_ALIASES[matches[0]] if matches else None
