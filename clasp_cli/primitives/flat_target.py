"""Where the flat garment would have a keypoint, given where the other visible keypoints lie now.

The grounding's flat-layout estimate is fitted to the trusted (visible) keypoints other than the one
asked about (clasp_cli/garments/flat_fit.py); the fitted layout's position of the keypoint is the answer.
Its residual on the others says how much to trust it.
"""

from __future__ import annotations

import numpy as np

from clasp_cli.garments.flat_fit import fit_layout
from clasp_cli.primitives.base import PrimitiveError

MIN_REFERENCES = 3


def flat_position(grounding, name: str) -> tuple[np.ndarray, float]:
    """(x, y, 0) where the flat garment would have `name`, and the fit's residual on the others."""
    flat = grounding.flat
    if flat is None or name not in flat:
        raise PrimitiveError(f'no flat-layout estimate for "{name}"')
    trusted = grounding.trusted if grounding.trusted is not None else set(grounding.points)
    names = [n for n in flat if n != name and n in trusted and n in grounding.points]
    if len(names) < MIN_REFERENCES:
        raise PrimitiveError(
            f'"{name}": {len(names)} other visible keypoints; {MIN_REFERENCES} are needed to tell where '
            "the flat garment would have it"
        )
    fitted, residual = fit_layout(flat, grounding.points, names)
    xy = fitted(flat[name])
    return np.array([xy[0], xy[1], 0.0]), residual
