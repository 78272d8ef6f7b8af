"""Which trials a benchmark runs: per task, N trials with distinct seeds and garment instances."""

from __future__ import annotations

import zlib
from dataclasses import asdict, dataclass


@dataclass(frozen=True)
class Trial:
    task: str
    trial: int
    seed: int
    garment: str
    variant: int
    split: str

    @property
    def key(self) -> tuple[str, int]:
        return (self.task, self.trial)

    def to_dict(self) -> dict:
        return asdict(self)


def trial_seed(task_id: str, index: int, base_seed: int = 0) -> int:
    """A seed per (task, trial): stable across runs and machines, distinct across tasks."""
    return (zlib.crc32(task_id.encode()) * 1_000_003 + index * 7_919 + base_seed * 104_729) % (2**31 - 1)


def make_trials(tasks, n_trials: int, base_seed: int = 0) -> list[Trial]:
    """Trials for LoadedTasks, interleaved across tasks so that a partial run covers every task."""
    from clasp_cli.episode import choose_variant

    trials = []
    for index in range(n_trials):
        for loaded in tasks:
            task = loaded.task
            seed = trial_seed(task.id, index, base_seed)
            variant = choose_variant(task.garment, task.split, seed)
            trials.append(Trial(task.id, index, seed, task.garment, variant, task.split))
    return trials
