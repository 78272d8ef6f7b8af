"""Hand-made keypoint sets shared by tests."""

from __future__ import annotations

# A 0.4 m towel centred at the origin, resting at z = 3 mm.
TOWEL = {  # a 0.4 m towel centred at the origin, resting at z = 3 mm
    "top left": [-0.2, 0.2, 0.003], "top right": [0.2, 0.2, 0.003], "bottom left": [-0.2, -0.2, 0.003],
    "bottom right": [0.2, -0.2, 0.003], "top middle": [0.0, 0.2, 0.003], "bottom middle": [0.0, -0.2, 0.003],
    "left middle": [-0.2, 0.0, 0.003], "right middle": [0.2, 0.0, 0.003], "center": [0.0, 0.0, 0.003],
}  # fmt: skip
