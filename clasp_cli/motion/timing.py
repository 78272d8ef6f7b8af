"""Time-optimal timing of a geometric path under velocity and acceleration limits (TOPP-RA).

Each piece of the path is timed from rest to rest with toppra's reachability algorithm: one
JointVelocityConstraint and one JointAccelerationConstraint over the path's d coordinates (the three
Cartesian axes here, a robot's joints in a joint-space model; nothing below assumes d = 3).
"""

from __future__ import annotations

import functools
import logging

import numpy as np
import toppra
import toppra.algorithm
import toppra.constraint

from clasp_cli.motion.errors import InfeasibleMotion
from clasp_cli.motion.limits import MotionLimits
from clasp_cli.motion.path import GeometricPath
from clasp_cli.motion.trajectory import Trajectory

# toppra logs a warning for every failed solve; we raise InfeasibleMotion with the same facts instead.
logging.getLogger("toppra").setLevel(logging.ERROR)

# TOPP-RA grid points on a straight segment: the limits are constant along a line, and 50 points
# already give durations within 1e-4 of the closed-form optimum (docs/motion.md); more only cost time.
LINEAR_GRIDPOINTS = 50


def _knots(piece: toppra.SplineInterpolator, gridpoints: np.ndarray, sd: np.ndarray) -> Trajectory:
    """The knots of toppra's constant-acceleration parametrisation (ParametrizeConstAccel).

    Between grid points s_i and s_{i+1} the path acceleration sdd is constant, so the interval lasts
    2 (s_{i+1} - s_i) / (sd_i + sd_{i+1}); the gripper's velocity is p'(s) sd and its acceleration
    p''(s) sd^2 + p'(s) sdd.
    """
    ds = np.diff(gridpoints)
    with np.errstate(divide="ignore", invalid="ignore"):
        dts = 2.0 * ds / (sd[:-1] + sd[1:])
        sdd = (sd[1:] ** 2 - sd[:-1] ** 2) / (2.0 * ds)
    if not (np.all(np.isfinite(dts)) and np.all(dts > 0)):
        raise InfeasibleMotion("TOPP-RA's solution stops inside the path (zero speed between grid points)")
    times = np.concatenate([[0.0], np.cumsum(dts)])
    sdd = np.concatenate([sdd, sdd[-1:]])  # the last knot keeps the final interval's acceleration
    d1, d2 = piece(gridpoints, 1), piece(gridpoints, 2)
    positions = piece(gridpoints)
    # Start and end on the waypoints bit for bit, so consecutive pieces and steps join exactly.
    _, knots = piece.waypoints
    positions[0], positions[-1] = knots[0], knots[-1]
    return Trajectory(
        times=times,
        positions=positions,
        velocities=d1 * sd[:, None],
        accelerations=d2 * sd[:, None] ** 2 + d1 * sdd[:, None],
    )


@functools.lru_cache(maxsize=16)
def _constraints(limits: MotionLimits) -> tuple[toppra.constraint.Constraint, ...]:
    """toppra's constraint objects for `limits`; they hold no path state, so one pair serves every path
    (building them formats the limits into strings, a good part of a short segment's timing cost)."""
    return (
        toppra.constraint.JointVelocityConstraint(np.asarray(limits.v_max)),
        toppra.constraint.JointAccelerationConstraint(np.asarray(limits.a_max)),
    )


def _time_piece(piece: toppra.SplineInterpolator, limits: MotionLimits, linear: bool) -> Trajectory:
    constraints = list(_constraints(limits))
    s0, s1 = (float(x) for x in piece.path_interval)
    # Splines: let toppra place grid points by curvature (its default); lines need only a few.
    grid = np.linspace(s0, s1, LINEAR_GRIDPOINTS) if linear else None
    try:
        algorithm = toppra.algorithm.TOPPRA(
            constraints, piece, gridpoints=grid, parametrizer="ParametrizeConstAccel"
        )
        solution = algorithm.compute_trajectory(0.0, 0.0)
    except ValueError as err:  # toppra raises ValueError when it cannot grid a path
        raise InfeasibleMotion(f"TOPP-RA could not set up the path: {err}") from err
    data = algorithm.problem_data
    if solution is None or data.sd_vec is None:
        raise InfeasibleMotion(
            f"TOPP-RA found no rest-to-rest timing for a path of length {s1 - s0:.4g} "
            f"(return code {data.return_code}) under v_max={limits.v_max}, a_max={limits.a_max}"
        )
    sd = np.maximum(np.asarray(data.sd_vec, dtype=float), 0.0)
    sd[0] = sd[-1] = 0.0  # rest to rest, exactly, whatever the solver's round-off
    return _within_limits(_knots(piece, np.asarray(data.gridpoints, dtype=float), sd), limits)


def _within_limits(traj: Trajectory, limits: MotionLimits) -> Trajectory:
    """`traj` slowed down uniformly, if need be, until it meets `limits` everywhere between knots too.

    TOPP-RA enforces the limits at its grid points only; on a curved spline the acceleration between
    them overshoots by a few per cent (docs/motion.md). Slowing time by c scales velocities by 1/c and
    accelerations by 1/c^2, so the smallest sufficient c follows from the exact peaks. Straight
    segments come out with c = 1 up to round-off.
    """
    v_peak, a_peak = traj.peak_rates()
    c = max(1.0, float(np.max(v_peak / limits.v_max)), float(np.sqrt(np.max(a_peak / limits.a_max))))
    return traj if c <= 1.0 else traj.retime(traj.duration * c)


def time_parameterize(path: GeometricPath, limits: MotionLimits | None = None) -> Trajectory:
    """The fastest trajectory along `path` within `limits`, starting and ending at rest.

    Linear paths stop at every waypoint (each segment timed on its own); spline paths stop only at
    the ends. A single-point path gives a zero-duration trajectory. Raises InfeasibleMotion when the
    limits do not fit the path's dimension or TOPP-RA finds no solution.
    """
    limits = MotionLimits() if limits is None else limits
    if limits.dof != path.dof:
        raise InfeasibleMotion(f"limits cover {limits.dof} coordinates but the path has {path.dof}")
    if path.is_stationary:
        return Trajectory.still(path.waypoints[0])
    linear = path.mode == "linear"
    return Trajectory.concat([_time_piece(p, limits, linear) for p in path.pieces()])
