"""Trial functions standing in for episodes, importable by spawned worker processes."""

from __future__ import annotations

import os
import time


def quick(trial, config) -> dict:
    # Deterministic pseudo-outcome so summaries are checkable.
    return trial.to_dict() | {
        "success": trial.trial % 2 == 0,
        "reason": "fake",
        "stage": "done",
        "metric": {"x": float(trial.trial)},
        "timings": {},
        "wall_time": 0.01,
    }


def slow(trial, config) -> dict:
    time.sleep(float(os.environ.get("CLASP_FAKE_DELAY", "0.2")))
    return quick(trial, config)


def crashing(trial, config) -> dict:
    from clasp_cli.bench.runner import TrialConfig, run_trial

    if trial.trial == 1:
        # Through the real wrapper: an exception inside the episode (here: a planner that does not
        # exist) must come back as a failed record, not stop the bench.
        return run_trial(trial, TrialConfig(planner="no-such-planner"))
    return quick(trial, config)


def slow_noting_pid(trial, config) -> dict:
    # Each worker leaves its process id in CLASP_FAKE_PIDS, so a test can check it is gone after a kill.
    folder = os.environ["CLASP_FAKE_PIDS"]
    with open(os.path.join(folder, str(os.getpid())), "w"):
        pass
    return slow(trial, config)
