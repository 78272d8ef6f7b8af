"""The primitives' one error type, in a module of its own so that base.py and locate.py both import it
without importing each other."""

from __future__ import annotations


class PrimitiveError(ValueError):
    """A step that cannot be turned into motion (e.g. no implementation, a target out of reach)."""
