"""The detector's heatmap channel layout: every category's descriptors, concatenated in ontology order.

One network serves all four categories; a sample supervises only its own category's channels, and
detection reads only the requested category's channels, so the layout is a pure bookkeeping device.
"""

from __future__ import annotations

from clasp_cli.garments.ontology import DESCRIPTORS


def channel_layout(descriptors: dict[str, tuple[str, ...] | list[str]] | None = None) -> dict[str, slice]:
    """Category -> slice of its channels in the concatenated layout."""
    descriptors = DESCRIPTORS if descriptors is None else descriptors
    layout: dict[str, slice] = {}
    start = 0
    for category, names in descriptors.items():
        layout[category] = slice(start, start + len(names))
        start += len(names)
    return layout


def num_channels(descriptors: dict[str, tuple[str, ...] | list[str]] | None = None) -> int:
    descriptors = DESCRIPTORS if descriptors is None else descriptors
    return sum(len(names) for names in descriptors.values())
