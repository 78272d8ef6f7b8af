"""Perception's errors, in a module without torch, so a command can catch them without importing it."""

from __future__ import annotations


class CheckpointError(ValueError):
    """A checkpoint that cannot be used: unreadable, corrupt, or not made for this model/ontology (or, at
    detection, without channels for the garment asked for); the message says which and what to do."""
