"""Property tests: random primitive-like waypoint sets always give valid, limit-abiding motion."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from clasp_cli.motion import MotionLimits, make_path, time_parameterize

DT = 1 / 240
REL = 1e-3

# Waypoints in a tabletop workspace (metres), 2-8 per path, like one primitive step's.
coords = st.floats(min_value=-0.4, max_value=0.4, allow_nan=False, width=64)
waypoint_sets = st.integers(min_value=2, max_value=8).flatmap(
    lambda k: arrays(np.float64, (k, 3), elements=coords)
)
limit_sets = st.tuples(st.floats(min_value=0.05, max_value=1.0), st.floats(min_value=0.2, max_value=3.0)).map(
    lambda va: MotionLimits.uniform(*va)
)


def distance_to_samples(points: np.ndarray, samples: np.ndarray) -> np.ndarray:
    return np.linalg.norm(points[:, None, :] - samples[None, :, :], axis=2).min(axis=1)


@settings(max_examples=40, deadline=None)
@given(waypoints=waypoint_sets, limits=limit_sets, mode=st.sampled_from(["linear", "spline"]))
def test_random_paths_keep_limits_end_at_rest_and_visit_every_waypoint(waypoints, limits, mode):
    path = make_path(waypoints, mode)
    s = time_parameterize(path, limits).sample(DT)
    assert np.all(np.abs(s.velocities) <= np.asarray(limits.v_max) * (1 + REL))
    assert np.all(np.abs(s.accelerations) <= np.asarray(limits.a_max) * (1 + REL))
    assert np.all(s.velocities[0] == 0) and np.all(s.velocities[-1] == 0)
    np.testing.assert_array_equal(s.positions[0], path.waypoints[0])
    np.testing.assert_array_equal(s.positions[-1], path.waypoints[-1])
    # Between two samples the gripper moves at most v_max * dt, so it passes within that of each waypoint.
    reach = float(np.linalg.norm(limits.v_max)) * DT
    assert np.all(distance_to_samples(path.waypoints, s.positions) <= reach + 1e-9)
