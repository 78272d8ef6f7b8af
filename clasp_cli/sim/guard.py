"""The stability guard: is the cloth state still physical? If not, why not.

An exploding mass-spring cloth does not stop by itself: its nodes tunnel through the table and fly off,
and each step of the exploded cloth then costs seconds of contact solving. The guard looks at every
step's nodes so an episode ends at the first bad step, with a reason the caller can report.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clasp_cli.sim.params import GuardLimits


@dataclass(frozen=True)
class SimStatus:
    ok: bool = True
    reason: str = ""


OK = SimStatus()


def check_state(positions: np.ndarray, velocities: np.ndarray, limits: GuardLimits, step: int) -> SimStatus:
    """OK, or a failed status naming the first problem found at simulation step `step`."""
    if not np.isfinite(positions).all():
        bad = int(np.flatnonzero(~np.isfinite(positions).all(axis=1))[0])
        return SimStatus(False, f"node {bad} position is not finite (NaN/inf) at step {step}")
    lowest = int(np.argmin(positions[:, 2]))
    if positions[lowest, 2] < limits.min_z:
        return SimStatus(
            False, f"node {lowest} went through the table (z = {positions[lowest, 2]:.3f} m) at step {step}"
        )
    far = np.einsum("ij,ij->i", positions, positions)
    farthest = int(np.argmax(far))
    if far[farthest] > limits.max_distance**2:
        return SimStatus(
            False,
            f"node {farthest} left the workspace ({np.sqrt(far[farthest]):.2f} m from the origin) "
            f"at step {step}",
        )
    speed = np.einsum("ij,ij->i", velocities, velocities)
    fastest = int(np.argmax(speed))
    if speed[fastest] > limits.max_speed**2:
        return SimStatus(
            False,
            f"the cloth exploded: node {fastest} moves at {np.sqrt(speed[fastest]):.1f} m/s at step {step} "
            f"(limit {limits.max_speed:g} m/s)",
        )
    return OK
