"""Distributed data-parallel training (DDP) under `torchrun`, and the one-process case as world 1.

`torchrun --nproc_per_node=N -m clasp_cli train keypoints ...` starts N processes and sets RANK,
WORLD_SIZE, LOCAL_RANK, MASTER_ADDR and MASTER_PORT in each; `Rank.from_env` reads them and `setup`
joins the process group (nccl for CUDA devices, gloo on CPU). The training loop (loop.py) reads the
group back with `Rank.current`, so `train()` stays one function for one process and for N.

What each rank does: the same model init (same seed), the same batch generator state (each keeps its
slice of the global batch, batches.py), gradients averaged by DDP, and only rank 0 writes the
checkpoints, the log and the progress lines.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from datetime import timedelta

import torch
from torch import distributed as dist


@dataclass(frozen=True)
class Rank:
    rank: int = 0
    world: int = 1
    local_rank: int = 0

    @property
    def main(self) -> bool:
        """The one process that writes files and prints."""
        return self.rank == 0

    @property
    def distributed(self) -> bool:
        return self.world > 1

    @property
    def shard(self) -> tuple[int, int]:
        return self.rank, self.world

    @classmethod
    def from_env(cls) -> Rank:
        """What torchrun (or any env:// launcher) set; one process when nothing is set."""

        def number(name: str, default: int) -> int:
            try:
                return int(os.environ.get(name, default))
            except ValueError:
                return default

        return cls(number("RANK", 0), number("WORLD_SIZE", 1), number("LOCAL_RANK", 0))

    @classmethod
    def current(cls) -> Rank:
        """The initialised process group's rank, or one process."""
        if dist.is_available() and dist.is_initialized():
            return cls(dist.get_rank(), dist.get_world_size(), int(os.environ.get("LOCAL_RANK", 0)))
        return cls()


def backend_for(device: str) -> str:
    return "nccl" if device.startswith("cuda") else "gloo"


def setup(rank: Rank, device: str, timeout_minutes: float = 30.0) -> str:
    """Join the process group for a distributed run; returns the device this rank trains on
    (`cuda:LOCAL_RANK` for CUDA: one GPU per process). One process: nothing to join."""
    if not rank.distributed:
        return device
    if device.startswith("cuda"):
        if not torch.cuda.is_available():
            raise RuntimeError("--device cuda asked, but torch sees no CUDA device")
        device = f"cuda:{rank.local_rank}"
        torch.cuda.set_device(device)
    if not dist.is_initialized():
        dist.init_process_group(
            backend_for(device),
            init_method="env://",
            rank=rank.rank,
            world_size=rank.world,
            timeout=timedelta(minutes=timeout_minutes),
        )
    return device


def teardown() -> None:
    if dist.is_available() and dist.is_initialized():
        dist.destroy_process_group()


def agree_max(value: int, device: str) -> int:
    """The largest of every rank's ``value``, on every rank: a stop (a signal, a spent time budget)
    must happen at the same step everywhere, or the others would wait for a gradient exchange that
    never comes. One process: the value itself."""
    if not (dist.is_available() and dist.is_initialized()):
        return value
    tensor = torch.tensor([value], dtype=torch.int64, device=device)  # nccl reduces device tensors only
    dist.all_reduce(tensor, op=dist.ReduceOp.MAX)
    return int(tensor.item())


def mean_over_ranks(value: float, device: str) -> float:
    if not (dist.is_available() and dist.is_initialized()):
        return value
    tensor = torch.tensor([value], dtype=torch.float64 if device == "cpu" else torch.float32, device=device)
    dist.all_reduce(tensor, op=dist.ReduceOp.SUM)
    return float(tensor.item()) / dist.get_world_size()


def wait_for_data(ready: Callable[[], bool], poll_seconds: float = 2.0) -> None:
    """Block until ``ready()`` is true: the ranks other than 0 wait so while rank 0 makes the dataset and
    its cache, before the process group exists (a collective barrier would time out on a long
    generation). torchrun stops the waiting ranks if rank 0 fails."""
    while not ready():
        time.sleep(poll_seconds)
