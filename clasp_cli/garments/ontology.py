"""The garment ontology: the categories and their ordered keypoint descriptors, read from the cards.

The facts live on the garment cards (clasp_cli/garments/cards/); this module is the light, flat view
every room reads. A category's descriptor order is the detector's heatmap channel order, so never
reorder a card's list: append instead.
Convention: left/right/top/bottom are as seen in the top-down camera image with the garment's opening
(collar, waist) toward the image top; for a towel, by image position.
"""

from __future__ import annotations

import difflib
import re

from clasp_cli.garments.card import GarmentCard
from clasp_cli.garments.cards import all_cards

CARDS: dict[str, GarmentCard] = {card.name: card for card in all_cards()}

DESCRIPTORS: dict[str, tuple[str, ...]] = {name: card.descriptors for name, card in CARDS.items()}

CATEGORIES: tuple[str, ...] = tuple(DESCRIPTORS)


def _normalise(text: str) -> str:
    """Lower-case, hyphens/underscores as spaces, single spaces: 'T-Shirt' -> 't shirt'."""
    return re.sub(r"\s+", " ", re.sub(r"[-_]", " ", text.strip().lower()))


# Input spellings people (and LLMs) use for categories; keys are normalised (see _normalise).
GARMENT_ALIASES: dict[str, str] = {
    _normalise(alias): card.name for card in CARDS.values() for alias in (card.name, *card.aliases)
}

# Descriptor synonyms per category (normalised spelling -> canonical descriptor).
DESCRIPTOR_ALIASES: dict[str, dict[str, str]] = {
    name: dict(card.descriptor_aliases) for name, card in CARDS.items()
}


def card(category: str) -> GarmentCard:
    """The card of a canonical category name (KeyError when unknown: check it with canonical_garment)."""
    return CARDS[category]


def display_name(category: str) -> str:
    return CARDS[category].display_name


def category_list(conjunction: str = "or") -> str:
    """The categories as prose, for help texts and errors: 'towel, tshirt, trousers or skirt'."""
    return (
        f"{', '.join(CATEGORIES[:-1])} {conjunction} {CATEGORIES[-1]}"
        if len(CATEGORIES) > 1
        else CATEGORIES[0]
    )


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
