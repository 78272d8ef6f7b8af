"""The garment cards, one module per category: adding a garment is adding a module here.

Every module of this package that defines `CARD` is a category; the cards are ordered by
`channel_order` (the detector's heatmap channel order), which must run 0, 1, 2, ... without gaps, so a
new card takes the next number and no existing channel moves.
"""

from __future__ import annotations

import importlib
import pkgutil
from functools import lru_cache

from clasp_cli.garments.card import GarmentCard


class CardError(ValueError):
    """The cards disagree with each other or with themselves; the message names the card and the fact."""


@lru_cache(maxsize=1)
def all_cards() -> tuple[GarmentCard, ...]:
    """Every card, in channel order (checked: complete, consistent, spellings unique)."""
    cards: list[GarmentCard] = []
    for module in pkgutil.iter_modules(__path__):
        card = getattr(importlib.import_module(f"{__name__}.{module.name}"), "CARD", None)
        if isinstance(card, GarmentCard):
            cards.append(card)
    cards.sort(key=lambda c: c.channel_order)
    _check(cards)
    return tuple(cards)


def _check(cards: list[GarmentCard]) -> None:
    orders = [c.channel_order for c in cards]
    if orders != list(range(len(cards))):
        raise CardError(f"garment cards' channel_order must run 0..{len(cards) - 1} without gaps: {orders}")
    names = [c.name for c in cards]
    seeds = [c.mesh_seed for c in cards]
    if len(set(names)) != len(names) or len(set(seeds)) != len(seeds):
        raise CardError("two garment cards share a name or a mesh_seed")
    spelling: dict[str, str] = {}
    for card in cards:
        for problem in card.problems():
            raise CardError(f"garment card {card.name!r}: {problem}")
        for neighbour in card.neighbours:
            if neighbour not in names:
                raise CardError(f"garment card {card.name!r}: neighbour {neighbour!r} is not a garment")
        for alias in (card.name, *card.aliases):
            if spelling.setdefault(alias, card.name) != card.name:
                raise CardError(f"{alias!r} is a spelling of both {spelling[alias]!r} and {card.name!r}")
