"""Top-down garment masks for testing the silhouette fit and its names: an outline drawn flat, folded."""

from __future__ import annotations

import numpy as np


def folded_mask(mask: np.ndarray, fraction: float, axis: int) -> np.ndarray:
    """`mask` folded over a line at `fraction` of its extent along image `axis`: 0, the part left of the
    line laid over to the right (across the width); 1, the part above it laid down (the opening's end:
    a pattern's collar or waist lies at the image top)."""
    rows, cols = np.nonzero(mask)
    along = cols if axis == 0 else rows
    line = along.min() + fraction * (along.max() - along.min())
    keep = along >= line
    out = np.zeros_like(mask)
    out[rows[keep], cols[keep]] = True
    over = np.round(2 * line - along[~keep]).astype(int)
    if axis == 0:
        out[rows[~keep], over] = True
    else:
        out[over, cols[~keep]] = True
    return out
