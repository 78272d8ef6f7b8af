"""A held edge carried to the hanger or the box is turned along the receptacle at its full length."""

from __future__ import annotations

import numpy as np
import pytest

from clasp_cli.primitives.moveto import _turned_offsets

X = np.array([1.0, 0.0, 0.0])


@pytest.mark.parametrize("angle_deg", [0, 30, 60, 90, 135])
def test_the_edge_keeps_its_length_and_each_arm_its_side(angle_deg):
    a = np.radians(angle_deg)
    half = 0.2 * np.array([np.cos(a), np.sin(a), 0.0])
    starts = np.array([-half, half]) + [0.1, -0.3, 0.1]
    first, second = _turned_offsets(starts, X)
    assert np.linalg.norm(second - first) == pytest.approx(0.4)  # the edge's length, whatever its angle
    assert np.allclose(np.cross(first, X), 0) and np.allclose(np.cross(second, X), 0)  # along the axis
    if angle_deg != 90:  # each arm stays on its side of the middle (no crossing)
        assert np.sign(first @ X) == np.sign((starts[0] - starts.mean(axis=0)) @ X)
    else:
        assert first @ X < 0 < second @ X
