"""The stability guard: is the cloth state still physical? If not, why not.

An exploding mass-spring cloth does not stop by itself: its nodes tunnel through the table and fly off,
and each step of the exploded cloth then costs seconds of contact solving. The guard looks at every
step's nodes so an episode ends at the first bad step, with a reason the caller can report.

Speed alone does not tell an explosion from a snap-back: a stretched edge let go on the hanger bar moves
one or two nodes at 20-31 m/s for a step or two and then calms, while an explosion passes 100 m/s
within a step or two and keeps growing. `SpeedWatch` therefore fails at once only above the explosion
speed, and above the plain speed limit only when it lasts (several steps in a row) or is widespread (a
share of the nodes); tests/test_sim_guard.py replays recorded traces of both.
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


def check_state(
    positions: np.ndarray,
    velocities: np.ndarray,
    limits: GuardLimits,
    step: int,
    watch: SpeedWatch | None = None,
) -> SimStatus:
    """OK, or a failed status naming the first problem found at simulation step `step`. Speeds are judged
    by `watch` (which remembers earlier steps); without one, a single step is judged on its own."""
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
    return (watch if watch is not None else SpeedWatch(limits)).judge(velocities, step)


@dataclass
class SpeedWatch:
    """Judges node speeds step after step: explosions at once, fast motion only when it lasts or spreads."""

    limits: GuardLimits
    fast_run: int = 0  # consecutive steps so far with a node above limits.max_speed

    def reset(self) -> None:
        self.fast_run = 0

    def judge(self, velocities: np.ndarray, step: int) -> SimStatus:
        limits = self.limits
        speed2 = np.einsum("ij,ij->i", velocities, velocities)
        fastest = int(np.argmax(speed2)) if len(speed2) else 0
        top = float(np.sqrt(speed2[fastest])) if len(speed2) else 0.0
        if top > limits.explosion_speed:
            return SimStatus(
                False,
                f"the cloth exploded: node {fastest} moves at {top:.1f} m/s at step {step} "
                f"(explosion limit {limits.explosion_speed:g} m/s)",
            )
        if top <= limits.max_speed:
            self.fast_run = 0
            return OK
        self.fast_run += 1
        fast = int(np.count_nonzero(speed2 > limits.max_speed**2))
        if fast > limits.fast_share * len(speed2):
            return SimStatus(
                False,
                f"the cloth exploded: {fast} of {len(speed2)} nodes move faster than {limits.max_speed:g} "
                f"m/s at step {step} (fastest {top:.1f} m/s)",
            )
        if self.fast_run >= limits.sustain_steps:
            return SimStatus(
                False,
                f"the cloth exploded: a node has moved faster than {limits.max_speed:g} m/s for "
                f"{self.fast_run} steps in a row at step {step} (node {fastest} at {top:.1f} m/s)",
            )
        return OK
