"""Batches from a FrameStore: clips for pre-training, single frames with targets for fine-tuning."""

from __future__ import annotations

import numpy as np
import torch

from clasp_cli.perception.dataset.loader import FrameStore
from clasp_cli.perception.heatmaps import gaussian_targets, image_to_heatmap
from clasp_cli.perception.orientation import orientation_targets

# Distributed training (DDP) draws the samples of the whole global batch, world x batch, from one
# generator that every rank holds in the same state, and each rank keeps its own slice of them: the
# ranks' samples differ (what a DistributedSampler gives), N ranks of batch B see exactly the batches
# of one process with batch N x B, and rank 0's saved generator state resumes all of them.
Shard = tuple[int, int]  # (rank, world); (0, 1) for one process


def _rows(shard: Shard, batch: int) -> slice:
    rank, _ = shard
    return slice(rank * batch, (rank + 1) * batch)


def clip_batch(
    store: FrameStore, rng: np.random.Generator, batch: int, frames: int, shard: Shard = (0, 1)
) -> torch.Tensor:
    """(B, frames, S, S): consecutive frames from random sequences at random start frames."""
    total = batch * shard[1]
    seq = rng.integers(0, len(store), size=total)[_rows(shard, batch)]
    start = rng.integers(0, store.frames - frames + 1, size=total)[_rows(shard, batch)]
    clips = np.stack([store.inputs[s, t : t + frames] for s, t in zip(seq, start, strict=True)])
    return torch.from_numpy(clips.astype(np.float32))


def sample_frames(
    store: FrameStore, rng: np.random.Generator, batch: int, shard: Shard = (0, 1)
) -> tuple[np.ndarray, np.ndarray]:
    total = batch * shard[1]
    seq = rng.integers(0, len(store), size=total)
    frame = rng.integers(0, store.frames, size=total)
    return seq[_rows(shard, batch)], frame[_rows(shard, batch)]


def keypoint_batch(
    store: FrameStore,
    seq: np.ndarray,
    frame: np.ndarray,
    stride: float,
    heatmap_size: int,
    sigma: float,
    occluded_weight: float,
    frames: int = 1,
) -> dict[str, torch.Tensor]:
    """Inputs (B, frames, S, S) ending at ``frame``, Gaussian targets, per-channel loss weights, and the
    garment's orientation as (cos, sin) where it is determined (``oriented``)."""
    clips = []
    for s, t in zip(seq, frame, strict=True):
        first = max(0, t - frames + 1)
        clip = store.inputs[s, first : t + 1]
        if clip.shape[0] < frames:  # the start of a sequence: repeat its first frame
            clip = np.concatenate([np.repeat(clip[:1], frames - clip.shape[0], axis=0), clip])
        clips.append(clip)
    uv = torch.from_numpy(store.uv[seq, frame])
    visible = torch.from_numpy(store.visible[seq, frame])
    in_image = torch.from_numpy(store.in_image[seq, frame])
    xy = image_to_heatmap(uv, stride)
    targets = gaussian_targets(xy, (heatmap_size, heatmap_size), sigma)
    weight = torch.where(visible, 1.0, torch.where(in_image, occluded_weight, 0.0))
    orientation, oriented = orientation_targets(
        store.uv[seq, frame], store.in_image[seq, frame], store.category[seq]
    )
    return {
        "input": torch.from_numpy(np.stack(clips).astype(np.float32)),
        "target": targets,
        "weight": weight,
        "xy": xy,
        "visible": visible,
        "in_image": in_image,
        "orientation": torch.from_numpy(orientation),
        "oriented": torch.from_numpy(oriented),
    }
