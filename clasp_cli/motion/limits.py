"""Velocity and acceleration limits, one pair per coordinate of the path (axis or joint)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from clasp_cli.motion.errors import InfeasibleMotion


def _as_limits(name: str, value: float | Sequence[float], dof: int | None) -> tuple[float, ...]:
    values = np.atleast_1d(np.asarray(value, dtype=float))
    if values.ndim != 1:
        raise InfeasibleMotion(f"{name} must be a number or a flat sequence, got shape {values.shape}")
    if dof is not None and values.size == 1:
        values = np.full(dof, values[0])
    for i, v in enumerate(values):
        if not (math.isfinite(v) and v > 0):
            raise InfeasibleMotion(f"{name}[{i}] = {v!r}: every limit must be positive and finite")
    return tuple(float(v) for v in values)


@dataclass(frozen=True)
class MotionLimits:
    """Symmetric per-coordinate limits |dq_i/dt| <= v_max[i], |d2q_i/dt2| <= a_max[i].

    The defaults describe a tabletop arm's end effector in Cartesian space (x, y, z), in m/s and m/s^2:
    0.5 m/s and 1.5 m/s^2 per axis are moderate for a tabletop arm and slow enough that a held cloth
    follows the gripper without whipping. A real robot's own limits replace them (the paper's two
    Kinova Mico arms are planned with MoveIt, which applies the arms' limits). Per-axis (box) limits
    rather than a bound on the speed's norm because TOPP-RA's joint constraints are per coordinate;
    the same class then holds joint limits (rad/s, rad/s^2) for a joint-space model: pass d values.

    A scalar is broadcast to `dof` coordinates. Non-positive, infinite or NaN limits raise InfeasibleMotion.
    """

    v_max: tuple[float, ...] = (0.5, 0.5, 0.5)
    a_max: tuple[float, ...] = (1.5, 1.5, 1.5)

    def __post_init__(self) -> None:
        v = _as_limits("v_max", self.v_max, None)
        a = _as_limits("a_max", self.a_max, len(v))
        if len(v) == 1 and len(a) > 1:
            v = v * len(a)
        if len(v) != len(a):
            raise InfeasibleMotion(f"v_max has {len(v)} entries but a_max has {len(a)}")
        object.__setattr__(self, "v_max", v)
        object.__setattr__(self, "a_max", a)

    @classmethod
    def uniform(cls, v_max: float = 0.5, a_max: float = 1.5, dof: int = 3) -> MotionLimits:
        """The same limits on each of `dof` coordinates."""
        if dof < 1:
            raise InfeasibleMotion(f"dof must be at least 1, got {dof}")
        return cls(v_max=(v_max,) * dof, a_max=(a_max,) * dof)

    @property
    def dof(self) -> int:
        """Number of coordinates the limits apply to."""
        return len(self.v_max)

    def scaled(self, factor: float) -> MotionLimits:
        """Limits slowed by `factor` in (0, 1]: velocities times factor, accelerations times factor^2.

        Time-scaling a trajectory by 1/factor scales its velocities and accelerations exactly so.
        """
        if not (0 < factor <= 1):
            raise InfeasibleMotion(f"scale factor must be in (0, 1], got {factor!r}")
        return MotionLimits(
            v_max=tuple(v * factor for v in self.v_max), a_max=tuple(a * factor**2 for a in self.a_max)
        )
