"""The drape sensor: how stretched the held edge is and how much of the garment is past the hanger bar."""

from __future__ import annotations

import numpy as np
import pytest

from clasp_cli.garments import make_garment
from clasp_cli.sim.drape import drape_state

# a strip of five nodes along x, 1 cm apart at rest, the bar along y through x = 0.025
REST = np.array([[0.01 * i, 0.0, 0.0] for i in range(5)])
EDGES = np.array([[i, i + 1] for i in range(4)])
BAR = np.array([0.025, 0.0, 0.0])
FAR = np.array([1.0, 0.0, 0.0])


def test_a_strip_at_rest_is_not_stretched_and_counts_the_nodes_past_the_bar():
    state = drape_state(REST, REST, EDGES, [4], BAR, FAR, 0.001)
    assert np.isclose(state.stretch, 1.0)
    assert np.isclose(state.past_share, 2 / 5) and state.held == 1


def test_stretch_is_read_near_the_held_nodes_only():
    nodes = REST.copy()
    nodes[4, 0] = 0.03 + 0.05  # the held end pulled 4 cm out: its edge is 5x its rest length
    assert np.isclose(drape_state(nodes, REST, EDGES, [4], BAR, FAR, 0.001).stretch, 5.0)
    far_from_it = nodes.copy()
    far_from_it[4] = REST[4]
    far_from_it[0, 0] = -0.05  # the same pull at the other end, three edges from the held node
    assert np.isclose(drape_state(far_from_it, REST, EDGES, [4], BAR, FAR, 0.001).stretch, 1.0)


def test_nothing_held_reads_no_stretch():
    assert drape_state(REST, REST, EDGES, [], BAR, FAR, 0.001).stretch == 1.0


@pytest.fixture(scope="module")
def towel():
    return make_garment("towel", 0, resolution=0.04)


def test_a_scene_reads_a_garment_held_on_the_table(make_scene, towel):
    with make_scene(None, towel) as scene:
        corner = scene.keypoints_3d()["top left"]
        assert scene.grasp("left", corner, 0.03).ok
        state = scene.drape_state(np.array([0.0, 2.0, 0.5]), np.array([0.0, 1.0, 0.0]), 0.01)
        assert state.held > 0 and 0.9 < state.stretch < 1.5
        assert state.past_share == 0.0  # the bar is 2 m away
