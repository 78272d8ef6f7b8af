"""Timed trajectories: knots (time, position, velocity), evaluated by cubic Hermite interpolation.

Hermite interpolation between knots that carry position and velocity reproduces any quadratic piece
exactly, and TOPP-RA's constant-acceleration output is quadratic in time between its grid points on
a straight segment; so resampling the knots loses nothing there, and elsewhere it errs only by the
tiny curvature of the path between grid points.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

# Two trajectories join when the first ends where the second starts, within this (path units, /s).
JOIN_TOLERANCE = 1e-6
# A duration within this fraction of a whole number of steps counts as that number (float noise).
_STEP_SLACK = 1e-9


def steps_for(duration: float, dt: float) -> int:
    """Whole dt steps needed to cover `duration`: 0 for no motion, else at least 1."""
    if not dt > 0:
        raise ValueError(f"dt must be positive, got {dt!r}")
    if duration <= 0:
        return 0
    return max(1, math.ceil(duration / dt - _STEP_SLACK))


def _frozen(a: ArrayLike, shape_name: str, ndim: int) -> np.ndarray:
    arr = np.array(a, dtype=float)
    if arr.ndim != ndim:
        raise ValueError(f"{shape_name} must have {ndim} dimensions, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{shape_name} contains NaN or infinite values")
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True)
class Trajectory:
    """Positions and velocities at knot times; times (T,) strictly increasing from 0, arrays (T, d).

    `accelerations` (T, d), when known, are the accelerations just after each knot (the last: just
    before it); they are informational, interpolation uses positions and velocities only.
    """

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray | None = None

    def __post_init__(self) -> None:
        times = _frozen(self.times, "times", 1)
        positions = _frozen(self.positions, "positions", 2)
        velocities = _frozen(self.velocities, "velocities", 2)
        if len(times) == 0 or times[0] != 0.0:
            raise ValueError("times must start at 0")
        if np.any(np.diff(times) <= 0):
            raise ValueError("times must be strictly increasing")
        if positions.shape != (len(times), positions.shape[1]) or velocities.shape != positions.shape:
            raise ValueError(
                f"positions {positions.shape} and velocities {velocities.shape} must be (T={len(times)}, d)"
            )
        object.__setattr__(self, "times", times)
        object.__setattr__(self, "positions", positions)
        object.__setattr__(self, "velocities", velocities)
        if self.accelerations is not None:
            acc = _frozen(self.accelerations, "accelerations", 2)
            if acc.shape != positions.shape:
                raise ValueError(f"accelerations {acc.shape} must match positions {positions.shape}")
            object.__setattr__(self, "accelerations", acc)

    # --- construction -------------------------------------------------------------------------------

    @classmethod
    def still(cls, position: ArrayLike, seconds: float = 0.0) -> Trajectory:
        """Standing at `position` for `seconds` (0: a single knot, a zero-duration trajectory)."""
        p = np.atleast_1d(np.asarray(position, dtype=float))
        if seconds < 0:
            raise ValueError(f"seconds must be non-negative, got {seconds!r}")
        n = 1 if seconds == 0 else 2
        times = np.array([0.0, seconds][:n])
        zeros = np.zeros((n, p.size))
        return cls(times, np.repeat(p[None], n, axis=0), zeros, zeros)

    @classmethod
    def concat(cls, segments: Sequence[Trajectory]) -> Trajectory:
        """Segments played one after the other; each must start where (and as fast as) the last ended.

        The knot at each junction takes the later segment's acceleration (the one that follows it).
        """
        if not segments:
            raise ValueError("concat needs at least one trajectory")
        dof = segments[0].dof
        times, pos, vel, acc = [segments[0].times], [segments[0].positions], [segments[0].velocities], []
        with_acc = all(s.accelerations is not None for s in segments)
        if with_acc:
            acc.append(np.array(segments[0].accelerations))
        offset = segments[0].duration
        for i, seg in enumerate(segments[1:], start=1):
            if seg.dof != dof:
                raise ValueError(f"segment {i} has dimension {seg.dof}, expected {dof}")
            jump = np.linalg.norm(seg.positions[0] - pos[-1][-1])
            kick = np.linalg.norm(seg.velocities[0] - vel[-1][-1])
            if jump > JOIN_TOLERANCE or kick > JOIN_TOLERANCE:
                raise ValueError(
                    f"segment {i} does not continue segment {i - 1}: position jumps {jump:.3g}, "
                    f"velocity jumps {kick:.3g}"
                )
            if with_acc and seg.accelerations is not None:  # with_acc: every segment has them
                acc[-1][-1] = seg.accelerations[0]
            if len(seg.times) > 1:
                times.append(seg.times[1:] + offset)
                pos.append(seg.positions[1:])
                vel.append(seg.velocities[1:])
                if with_acc and seg.accelerations is not None:
                    acc.append(np.array(seg.accelerations[1:]))
            offset += seg.duration
        return cls(
            np.concatenate(times),
            np.concatenate(pos),
            np.concatenate(vel),
            np.concatenate(acc) if with_acc else None,
        )

    # --- properties ---------------------------------------------------------------------------------

    @property
    def duration(self) -> float:
        """Seconds from the first knot to the last."""
        return float(self.times[-1])

    @property
    def dof(self) -> int:
        """Dimension d of each position."""
        return int(self.positions.shape[1])

    @property
    def start(self) -> np.ndarray:
        """First position."""
        return self.positions[0]

    @property
    def end(self) -> np.ndarray:
        """Last position."""
        return self.positions[-1]

    # --- evaluation ---------------------------------------------------------------------------------

    def evaluate(self, t: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity and acceleration (each (M, d)) at times t (M,), clamped to [0, duration]."""
        ts = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), 0.0, self.duration)
        if len(self.times) == 1:
            zeros = np.zeros((len(ts), self.dof))
            return np.repeat(self.positions, len(ts), axis=0), zeros, zeros.copy()
        i = np.clip(np.searchsorted(self.times, ts, side="right") - 1, 0, len(self.times) - 2)
        h = (self.times[i + 1] - self.times[i])[:, None]
        u = ((ts - self.times[i])[:, None]) / h
        p0, p1 = self.positions[i], self.positions[i + 1]
        m0, m1 = self.velocities[i] * h, self.velocities[i + 1] * h
        dp = p1 - p0
        u2, u3 = u * u, u * u * u
        # The Hermite basis written around p0 (h00 = 1 - h01): a still interval stays exactly still.
        pos = p0 + (3 * u2 - 2 * u3) * dp + (u3 - 2 * u2 + u) * m0 + (u3 - u2) * m1
        vel = ((6 * u - 6 * u2) * dp + (3 * u2 - 4 * u + 1) * m0 + (3 * u2 - 2 * u) * m1) / h
        acc = ((6 - 12 * u) * dp + (6 * u - 4) * m0 + (6 * u - 2) * m1) / h**2
        # Land on the knots exactly where asked (the final point above all), free of rounding.
        at_knot = np.isclose(u[:, 0], 1.0, rtol=0.0, atol=1e-12)
        pos[at_knot] = p1[at_knot]
        vel[at_knot] = self.velocities[i + 1][at_knot]
        return pos, vel, acc

    def peak_rates(self) -> tuple[np.ndarray, np.ndarray]:
        """Largest |velocity| and |acceleration| per coordinate over the whole interpolated trajectory.

        Exact for the Hermite interpolant: on each interval the velocity is a quadratic in time (its
        extremes lie at the ends or at the vertex) and the acceleration is linear (extremes at the ends).
        """
        if len(self.times) == 1:
            return np.zeros(self.dof), np.zeros(self.dof)
        h = np.diff(self.times)[:, None]
        p0, p1 = self.positions[:-1], self.positions[1:]
        m0, m1 = self.velocities[:-1] * h, self.velocities[1:] * h
        # Velocity * h = a u^2 + b u + m0 on u in [0, 1]; acceleration * h^2 = 2 a u + b.
        a = 6 * (p0 - p1) + 3 * (m0 + m1)
        b = 6 * (p1 - p0) - 4 * m0 - 2 * m1
        with np.errstate(divide="ignore", invalid="ignore"):
            u_star = np.where(np.abs(a) > 0, -b / (2 * a), 0.0)
        u_star = np.clip(u_star, 0.0, 1.0)
        v_star = np.abs(a * u_star**2 + b * u_star + m0) / h
        v_peak = np.maximum(np.abs(self.velocities).max(axis=0), v_star.max(axis=0))
        a_peak = np.maximum(np.abs(b), np.abs(2 * a + b)) / h**2
        return v_peak, a_peak.max(axis=0)

    def retime(self, duration: float) -> Trajectory:
        """The same path played uniformly slower, lasting `duration` >= self.duration.

        Stretching time by c = duration / self.duration divides velocities by c and accelerations by
        c^2, so every limit the original met still holds. A zero-duration trajectory stands still.
        """
        if duration < self.duration * (1 - _STEP_SLACK):
            raise ValueError(f"retime only slows down: {duration!r} s < {self.duration!r} s")
        if self.duration == 0.0:
            return Trajectory.still(self.start, duration)
        c = duration / self.duration
        acc = None if self.accelerations is None else self.accelerations / c**2
        return Trajectory(self.times * c, self.positions, self.velocities / c, acc)

    def sample(self, dt: float) -> Trajectory:
        """Samples every dt seconds, the first at the start and the last exactly at the end.

        The duration is first rounded up to a whole number of steps by `retime` (at most one step
        longer, only slower), so the grid is uniform and the final position is hit exactly.
        """
        n = steps_for(self.duration, dt)
        if n == 0:
            return Trajectory(
                self.times[:1], self.positions[:1], np.zeros((1, self.dof)), np.zeros((1, self.dof))
            )
        slow = self.retime(n * dt)
        t = np.arange(n + 1) * dt
        t[-1] = slow.duration
        pos, vel, acc = slow.evaluate(t)
        pos[-1], vel[-1] = slow.end, slow.velocities[-1]
        return Trajectory(np.arange(n + 1) * dt, pos, vel, acc)

    def hold(self, seconds: float, dt: float | None = None) -> Trajectory:
        """This trajectory, then standing still at its end for `seconds` (rounded up to whole dt steps).

        The trajectory must end at rest: a hold after a moving end would need an infinite deceleration.
        """
        if np.linalg.norm(self.velocities[-1]) > JOIN_TOLERANCE:
            raise ValueError("hold needs a trajectory that ends at rest")
        if dt is not None:
            seconds = steps_for(seconds, dt) * dt
        if seconds <= 0:
            return self
        return Trajectory.concat([self, Trajectory.still(self.end, seconds)])
