"""Motion layer: limits, paths, TOPP-RA timing, trajectories."""

from __future__ import annotations

import math

import numpy as np
import pytest
import toppra.algorithm

from clasp_cli.motion import (
    InfeasibleMotion,
    MotionLimits,
    Trajectory,
    dedupe_waypoints,
    make_path,
    time_parameterize,
)

DT = 1 / 240
V, A = 0.5, 1.5
REL = 1e-3  # tolerance on the limits, relative


def closed_form_duration(length: float, v: float = V, a: float = A) -> float:
    """Fastest rest-to-rest straight move: trapezoidal speed profile, or triangular when too short."""
    return length / v + v / a if length >= v * v / a else 2 * math.sqrt(length / a)


def assert_within_limits(traj: Trajectory, limits: MotionLimits) -> None:
    assert np.all(np.abs(traj.velocities) <= np.asarray(limits.v_max) * (1 + REL))
    assert traj.accelerations is not None
    assert np.all(np.abs(traj.accelerations) <= np.asarray(limits.a_max) * (1 + REL))


# --- limits ---------------------------------------------------------------------------------------


def test_default_limits_are_cartesian_per_axis():
    lim = MotionLimits()
    assert lim.dof == 3 and lim.v_max == (0.5, 0.5, 0.5) and lim.a_max == (1.5, 1.5, 1.5)


def test_scalar_limits_broadcast_and_uniform_builds_any_dof():
    assert MotionLimits(v_max=(0.2,), a_max=(1.0, 2.0)).v_max == (0.2, 0.2)
    assert MotionLimits.uniform(1.0, 2.0, dof=7).a_max == (2.0,) * 7


@pytest.mark.parametrize(
    "v, a", [((0.5, 0.0, 0.5), (1.5,) * 3), ((0.5,) * 3, (1.5, -1.0, 1.5)), ((math.inf,), (1.0,))]
)
def test_non_positive_or_infinite_limits_are_infeasible(v, a):
    with pytest.raises(InfeasibleMotion, match="positive and finite"):
        MotionLimits(v_max=v, a_max=a)


def test_limits_of_different_lengths_are_rejected():
    with pytest.raises(InfeasibleMotion, match="3 entries but a_max has 2"):
        MotionLimits(v_max=(1.0, 1.0, 1.0), a_max=(1.0, 1.0))


def test_scaled_limits_slow_velocity_linearly_and_acceleration_quadratically():
    lim = MotionLimits().scaled(0.5)
    assert lim.v_max == (0.25,) * 3 and lim.a_max == (0.375,) * 3


# --- paths ----------------------------------------------------------------------------------------


def test_consecutive_duplicate_waypoints_are_dropped():
    wp = dedupe_waypoints([[0, 0, 0], [0, 0, 0], [1, 0, 0], [1, 0, 1e-9], [0, 0, 0]])
    np.testing.assert_array_equal(wp, [[0, 0, 0], [1, 0, 0], [0, 0, 0]])


def test_path_is_parameterised_by_chord_length():
    path = make_path([[0, 0, 0], [0.3, 0, 0], [0.3, 0.4, 0]])
    np.testing.assert_allclose(path.s, [0.0, 0.3, 0.7])
    assert path.length == pytest.approx(0.7)


def test_bad_waypoints_are_rejected():
    with pytest.raises(InfeasibleMotion, match="NaN"):
        make_path([[0, 0, 0], [np.nan, 0, 0]])
    with pytest.raises(InfeasibleMotion, match="shape"):
        make_path(np.zeros((0, 3)))


DESCEND_LIFT_CARRY = [[0, 0, 0.15], [0, 0, 0.01], [0, 0, 0.15], [0.3, 0.1, 0.15], [0.3, 0.1, 0.01]]


def test_linear_path_stays_on_the_polyline():
    assert make_path(DESCEND_LIFT_CARRY).max_deviation() < 1e-12


def test_spline_through_sharp_corners_overshoots_and_densify_tames_it():
    plain = make_path(DESCEND_LIFT_CARRY, "spline").max_deviation()
    dense = make_path(DESCEND_LIFT_CARRY, "spline", densify=0.02).max_deviation()
    assert plain > 0.02  # centimetres off the straight moves
    assert dense < 0.003
    # The spline still passes through every waypoint.
    path = make_path(DESCEND_LIFT_CARRY, "spline", densify=0.02)
    piece = path.pieces()[0]
    for w in DESCEND_LIFT_CARRY:
        assert np.min(np.linalg.norm(piece(path.s) - np.asarray(w), axis=1)) < 1e-12


def test_densify_is_refused_for_linear_paths():
    with pytest.raises(InfeasibleMotion, match="spline"):
        make_path(DESCEND_LIFT_CARRY, "linear", densify=0.02)


# --- timing ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("length", [0.02, 0.1, 0.16, 0.2, 0.5, 1.0])
@pytest.mark.parametrize("axis", [0, 1, 2])
def test_straight_move_is_near_time_optimal(length, axis):
    end = np.zeros(3)
    end[axis] = length
    traj = time_parameterize(make_path([np.zeros(3), end]), MotionLimits())
    assert traj.duration == pytest.approx(closed_form_duration(length), rel=0.02)
    assert traj.duration >= closed_form_duration(length) * (1 - 1e-6)  # never faster than the optimum


def test_diagonal_move_respects_each_axis_limit():
    # x and y both move 0.4 m: each axis runs at its own limit, so the move takes as long as a 0.4 m
    # single-axis move (a norm bound would make it longer), and the speed's norm exceeds v_max.
    traj = time_parameterize(make_path([[0, 0, 0], [0.4, 0.4, 0]]))
    assert traj.duration == pytest.approx(closed_form_duration(0.4), rel=0.02)
    s = traj.sample(DT)
    assert_within_limits(s, MotionLimits())
    assert np.max(np.linalg.norm(s.velocities, axis=1)) > V * 1.3


def test_unequal_axis_limits_bind_on_the_slowest_axis():
    lim = MotionLimits(v_max=(0.5, 0.1, 0.5), a_max=(1.5, 0.3, 1.5))
    traj = time_parameterize(make_path([[0, 0, 0], [0.3, 0.3, 0]]), lim)
    assert traj.duration == pytest.approx(closed_form_duration(0.3, 0.1, 0.3), rel=0.02)
    assert_within_limits(traj.sample(DT), lim)


@pytest.mark.parametrize("mode, densify", [("linear", None), ("spline", None), ("spline", 0.02)])
def test_limits_hold_at_every_sample_and_motion_starts_and_ends_at_rest(mode, densify):
    traj = time_parameterize(make_path(DESCEND_LIFT_CARRY, mode, densify))
    s = traj.sample(DT)
    assert_within_limits(s, MotionLimits())
    np.testing.assert_array_equal(s.velocities[[0, -1]], 0.0)
    np.testing.assert_array_equal(s.positions[0], DESCEND_LIFT_CARRY[0])
    np.testing.assert_array_equal(s.positions[-1], DESCEND_LIFT_CARRY[-1])


def test_linear_path_stops_at_each_waypoint():
    traj = time_parameterize(make_path(DESCEND_LIFT_CARRY))
    for w in DESCEND_LIFT_CARRY:
        k = np.flatnonzero(np.all(traj.positions == np.asarray(w, dtype=float), axis=1))
        assert len(k) >= 1
        np.testing.assert_array_equal(traj.velocities[k], 0.0)


def test_spline_is_faster_than_stopping_at_corners_on_a_gentle_path():
    arc = [[0.1 * math.cos(t), 0.1 * math.sin(t), 0.1] for t in np.linspace(0, math.pi, 8)]
    linear = time_parameterize(make_path(arc)).duration
    spline = time_parameterize(make_path(arc, "spline")).duration
    assert spline < 0.8 * linear


def test_single_point_path_is_a_zero_duration_trajectory():
    traj = time_parameterize(make_path([[0.1, 0.2, 0.3], [0.1, 0.2, 0.3]]))
    assert traj.duration == 0.0
    np.testing.assert_array_equal(traj.positions, [[0.1, 0.2, 0.3]])
    assert len(traj.sample(DT).times) == 1


def test_limits_of_the_wrong_dimension_are_infeasible():
    with pytest.raises(InfeasibleMotion, match="7 coordinates but the path has 3"):
        time_parameterize(make_path([[0, 0, 0], [1, 0, 0]]), MotionLimits.uniform(dof=7))


def test_toppra_failure_raises_infeasible_motion(monkeypatch):
    monkeypatch.setattr(toppra.algorithm.TOPPRA, "compute_trajectory", lambda self, *a, **k: None)
    with pytest.raises(InfeasibleMotion, match="TOPP-RA found no rest-to-rest timing"):
        time_parameterize(make_path([[0, 0, 0], [0.1, 0, 0]]))


def test_joint_space_paths_of_any_dimension_are_timed():
    rng = np.random.default_rng(3)
    q = rng.uniform(-1.0, 1.0, size=(5, 7))
    lim = MotionLimits.uniform(v_max=1.0, a_max=3.0, dof=7)
    traj = time_parameterize(make_path(q, "spline"), lim)
    assert traj.dof == 7
    assert_within_limits(traj.sample(DT), lim)


# --- trajectories ---------------------------------------------------------------------------------


def straight(length: float = 0.3) -> Trajectory:
    return time_parameterize(make_path([[0, 0, 0], [length, 0, 0]]))


def test_sample_is_uniform_and_hits_the_final_point_exactly():
    traj = straight(0.3)
    s = traj.sample(DT)
    np.testing.assert_allclose(np.diff(s.times), DT, rtol=0, atol=1e-12)
    np.testing.assert_array_equal(s.positions[-1], [0.3, 0.0, 0.0])
    assert traj.duration <= s.duration < traj.duration + DT


def test_interpolation_between_knots_reproduces_the_trapezoid():
    # On a straight line the constant-acceleration timing is quadratic between knots: Hermite
    # interpolation reproduces it, so the speed anywhere matches the trapezoid's closed form.
    traj = straight(0.5)
    t = np.linspace(0.0, traj.duration, 997)
    _, v, _ = traj.evaluate(t)
    expected = np.minimum.reduce([A * t, np.full_like(t, V), A * (traj.duration - t)])
    np.testing.assert_allclose(v[:, 0], expected, rtol=0, atol=0.01 * V)
    # Sampling only rounds the duration up to whole steps: the peak speed drops by at most that ratio.
    s = traj.sample(DT)
    assert V / (1 + DT / traj.duration) * (1 - 1e-3) <= np.max(s.velocities[:, 0]) <= V * (1 + 1e-9)


def test_peak_rates_match_dense_evaluation():
    traj = time_parameterize(make_path(DESCEND_LIFT_CARRY, "spline"))
    v_peak, a_peak = traj.peak_rates()
    _, v, a = traj.evaluate(np.linspace(0, traj.duration, 20001))
    np.testing.assert_allclose(np.abs(v).max(axis=0), v_peak, rtol=1e-3)
    np.testing.assert_allclose(np.abs(a).max(axis=0), a_peak, rtol=2e-2)
    assert np.all(np.abs(v).max(axis=0) <= v_peak * (1 + 1e-9))
    assert np.all(np.abs(a).max(axis=0) <= a_peak * (1 + 1e-9))


def test_retime_only_slows_down_and_scales_rates():
    traj = straight()
    slow = traj.retime(2 * traj.duration)
    v0, a0 = traj.peak_rates()
    v1, a1 = slow.peak_rates()
    np.testing.assert_allclose(v1, v0 / 2)
    np.testing.assert_allclose(a1, a0 / 4)
    with pytest.raises(ValueError, match="only slows down"):
        traj.retime(traj.duration / 2)


def test_hold_stays_still_for_whole_steps():
    traj = straight().hold(0.1, DT)
    assert traj.duration == pytest.approx(straight().duration + math.ceil(0.1 / DT) * DT)
    p, v, _ = traj.evaluate(np.linspace(straight().duration, traj.duration, 50))
    np.testing.assert_allclose(p, [[0.3, 0, 0]] * 50, atol=1e-12)
    np.testing.assert_allclose(v, 0.0, atol=1e-12)


def test_concat_plays_segments_in_order_and_refuses_jumps():
    a = straight(0.2)
    b = time_parameterize(make_path([[0.2, 0, 0], [0.2, 0.1, 0]]))
    ab = Trajectory.concat([a, Trajectory.still([0.2, 0, 0]), b])
    assert ab.duration == pytest.approx(a.duration + b.duration)
    np.testing.assert_array_equal(ab.end, [0.2, 0.1, 0.0])
    with pytest.raises(ValueError, match="position jumps"):
        Trajectory.concat([a, time_parameterize(make_path([[0, 0, 0], [0, 0.1, 0]]))])


def test_trajectory_validates_its_arrays():
    with pytest.raises(ValueError, match="start at 0"):
        Trajectory(np.array([1.0, 2.0]), np.zeros((2, 3)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="strictly increasing"):
        Trajectory(np.array([0.0, 0.0]), np.zeros((2, 3)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="must be"):
        Trajectory(np.array([0.0, 1.0]), np.zeros((2, 3)), np.zeros((3, 3)))
