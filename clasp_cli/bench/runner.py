"""Running trials: in this process, in a local process pool (default), or on a Ray cluster."""

from __future__ import annotations

import time
import traceback
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from typing import Any

from clasp_cli.bench.trials import Trial
from clasp_cli.sim import DEFAULT_BACKEND


@dataclass(frozen=True)
class TrialConfig:
    """What every trial shares: keypoint source, planner and its options, extra task folders."""

    keypoints: str = "oracle"
    planner: str = "embedded"
    planner_options: dict[str, Any] = field(default_factory=dict)
    open_loop: bool = False  # the paper's execution instead of the closed loop
    max_cycles: int | None = None  # closed loop: override the families' cycle budgets
    audit_coverage: bool = False  # record the true coverage after each cycle (analysing the estimate)
    backend: str = DEFAULT_BACKEND  # cloth physics engine
    thumbnail_dir: str | None = None  # write each trial's before|after picture here (for the HTML report)
    initial_state: str | None = None  # every task starts so (e.g. rotated) instead of its file's state
    resolution: float | None = None  # garment node spacing, m (None: the garments' default)

    def identity(self) -> dict[str, Any]:
        """What makes two runs' records comparable: stored in every record, checked on --resume. The
        planner options say which model and server (an API key never enters them: it is read from the
        environment by the planner)."""
        return {
            "keypoints": self.keypoints,
            "planner": self.planner,
            "planner_options": dict(sorted(self.planner_options.items())),
            "open_loop": self.open_loop,
            "max_cycles": self.max_cycles,
            "backend": self.backend,
            **({"initial_state": self.initial_state} if self.initial_state else {}),
            **({"resolution": self.resolution} if self.resolution is not None else {}),
        }


def run_trial(trial: Trial, config: TrialConfig) -> dict:
    """One trial as a result record. Never raises: a crash is a failed trial with its reason."""
    start = time.perf_counter()
    record = trial.to_dict()
    try:
        from clasp_cli.dsl.task_library import default_tasks
        from clasp_cli.episode import EpisodeSpec, run_episode

        loaded = default_tasks()[trial.task]
        spec = EpisodeSpec(
            task=loaded,
            instruction=loaded.task.instructions[0],
            seed=trial.seed,
            variant=trial.variant,
            keypoints=config.keypoints,
            planner=config.planner,
            planner_options=dict(config.planner_options),
            open_loop=config.open_loop,
            max_cycles=config.max_cycles,
            audit_coverage=config.audit_coverage,
            backend=config.backend,
            initial_state=config.initial_state,
            resolution=config.resolution,
        )
        result = run_episode(spec)
        if config.thumbnail_dir is not None:  # a picture for the report; never part of the record
            from pathlib import Path

            from clasp_cli.bench.html_report import thumbnail_name, write_thumbnail

            write_thumbnail(result, Path(config.thumbnail_dir) / thumbnail_name(trial.task, trial.trial))
        episode = result.record()
        record.update(
            success=bool(result.success),
            reason=result.reason,
            stage=result.stage,
            metric=episode["metric"],
            timings=episode["timings"],
            sim_steps=result.sim_steps,
            plan=result.plan_text,
            loop=episode["loop"],
            cycles=episode["cycles"],
        )
    except BaseException as exc:  # noqa: BLE001 - a trial must never stop the bench
        if isinstance(exc, KeyboardInterrupt):
            raise
        record.update(
            success=False,
            stage="crash",
            reason=f"crash: {type(exc).__name__}: {exc}",
            metric={},
            timings={},
            traceback=traceback.format_exc(limit=8),
        )
    record["wall_time"] = round(time.perf_counter() - start, 3)
    return record


TrialFn = Callable[[Trial, TrialConfig], dict]


def run_local(
    trials: Iterable[Trial], config: TrialConfig, workers: int, fn: TrialFn = run_trial
) -> Iterator[dict]:
    """Records as trials finish, from `workers` processes (1: in this process)."""
    trials = list(trials)
    if workers <= 1:
        for trial in trials:
            yield fn(trial, config)
        return
    import multiprocessing

    # spawn, not fork: a forked child would inherit torch's thread pools and pybullet state.
    with ProcessPoolExecutor(
        max_workers=workers, mp_context=multiprocessing.get_context("spawn"), initializer=_worker_init
    ) as pool:
        try:
            pending = {pool.submit(fn, trial, config): trial for trial in trials[: workers * 2]}
            queue = iter(trials[workers * 2 :])
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    trial = pending.pop(future)
                    try:
                        yield future.result()
                    except Exception as exc:  # the worker process itself died
                        yield trial.to_dict() | {
                            "success": False,
                            "stage": "crash",
                            "metric": {},
                            "timings": {},
                            "reason": f"crash: worker died: {type(exc).__name__}: {exc}",
                        }
                    nxt = next(queue, None)
                    if nxt is not None:
                        pending[pool.submit(fn, nxt, config)] = nxt
        except BaseException:  # Ctrl-C, SIGTERM, or the caller stopped reading: stop now, not later
            _stop_pool(pool)
            raise


def _stop_pool(pool: ProcessPoolExecutor) -> None:
    """End the pool at once: queued trials cancelled, running ones' processes terminated (the store
    holds every finished trial; --resume reruns the others). Leaving the `with` block would instead
    wait for every running and queued trial, minutes after a Ctrl-C."""
    terminate = getattr(pool, "terminate_workers", None)  # Python 3.14
    if terminate is not None:
        terminate()
        return
    processes = list((getattr(pool, "_processes", None) or {}).values())  # before shutdown drops them
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        process.terminate()


# One thread per worker: W workers on W cores, no oversubscription. The variables are read when the BLAS
# and OpenMP runtimes load (numpy, torch), so they are set before any is imported in the worker; torch is
# not imported to set its threads (that alone cost a worker 1.1 s of start-up, for trials that never use it).
THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMEXPR_NUM_THREADS")


def _worker_init() -> None:
    import os

    from clasp_cli.orphans import exit_with_parent

    for name in THREAD_VARIABLES:
        os.environ.setdefault(name, "1")
    exit_with_parent()  # a killed bench leaves no worker running trials for nobody


def run_ray(
    trials: Iterable[Trial], config: TrialConfig, address: str | None = None, fn: TrialFn = run_trial
) -> Iterator[dict]:
    """The same trials as Ray tasks (`pip install "clasp-cloth[ray]"`), for clusters: one CPU a trial,
    records back to this process as they finish (clasp_cli/ray_executor.py)."""
    from clasp_cli.ray_executor import run_tasks

    def lost(trial: Trial, exc: Exception) -> dict:  # a lost node or worker: record it, keep going
        return trial.to_dict() | {
            "success": False,
            "stage": "crash",
            "metric": {},
            "timings": {},
            "reason": f"crash: ray task failed: {type(exc).__name__}: {exc}",
        }

    for _, record in run_tasks(fn, trials, config, address, on_failure=lost):
        yield record
