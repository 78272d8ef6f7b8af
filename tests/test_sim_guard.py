"""The stability guard tells an exploding cloth from a harmless snap-back.

The traces are real: every node's speed at every step around the fastest one of two bench trials,
recorded with the speed limits lifted (`benchmarks/guard_traces.py`; the commands are in its docstring).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from clasp_cli.sim.guard import SpeedWatch, check_state
from clasp_cli.sim.params import GuardLimits

TRACES = Path(__file__).parent / "data" / "guard"


def replay(name: str, limits: GuardLimits = GuardLimits()):
    """Feed a recorded trace to a fresh SpeedWatch; the first failed status and the trace's source."""
    data = np.load(TRACES / f"{name}.npz")
    speeds = data["speeds"].astype(float)
    watch = SpeedWatch(limits)
    for index, row in enumerate(speeds):
        velocities = np.zeros((len(row), 3))
        velocities[:, 0] = row  # the guard only reads the speed
        status = watch.judge(velocities, int(data["first_step"]) + index)
        if not status.ok:
            return status, json.loads(str(data["source"]))
    return None, json.loads(str(data["source"]))


def test_a_snap_back_on_the_hanger_bar_passes():
    failed, source = replay("snapback")
    assert source["task"] == "hang-towel" and source["peak_m_s"] > GuardLimits().max_speed
    assert failed is None


def test_an_explosion_fails_at_once_with_its_speed():
    failed, source = replay("explosion")
    assert source["peak_m_s"] > GuardLimits().explosion_speed
    assert failed is not None and "exploded" in failed.reason and "explosion limit" in failed.reason


def test_the_snap_back_would_have_failed_the_single_step_rule():
    """What changed: judged step by step with no tolerance for a short burst, the snap-back fails."""
    failed, _ = replay("snapback", GuardLimits(sustain_steps=1))
    assert failed is not None


def _burst(nodes: int, fast: int, speed: float) -> np.ndarray:
    velocities = np.zeros((nodes, 3))
    velocities[:fast, 2] = speed
    return velocities


def test_a_fast_node_that_stays_fast_fails_after_sustain_steps():
    limits = GuardLimits()
    watch = SpeedWatch(limits)
    verdicts = [watch.judge(_burst(300, 1, 40.0), step).ok for step in range(limits.sustain_steps)]
    assert verdicts == [True] * (limits.sustain_steps - 1) + [False]


def test_a_calm_step_resets_the_run():
    limits = GuardLimits()
    watch = SpeedWatch(limits)
    for step in range(5 * limits.sustain_steps):
        fast = step % limits.sustain_steps != 0  # never sustain_steps fast steps in a row
        assert watch.judge(_burst(300, 1, 40.0 if fast else 1.0), step).ok


def test_many_fast_nodes_fail_in_one_step():
    limits = GuardLimits()
    status = SpeedWatch(limits).judge(_burst(300, int(0.1 * 300), 30.0), 7)
    assert not status.ok and "30 of 300 nodes" in status.reason


@pytest.mark.parametrize("speed", [150.0, 1e4])
def test_check_state_without_a_watch_judges_one_step(speed):
    nodes = np.zeros((100, 3))
    assert not check_state(nodes, _burst(100, 1, speed), GuardLimits(), 3).ok
    assert check_state(nodes, _burst(100, 1, 30.0), GuardLimits(), 3).ok
