"""Training views of a dataset folder: every frame run once through the detection pre-processing and
held in memory (float16), with keypoints laid out in the detector's channel order.

The pre-processed arrays are cached next to the shards (cache-<split>.npz, written atomically), keyed
by the shard list, so a resumed or repeated training run does not redo the RANSAC fits.
"""

from __future__ import annotations

import hashlib
import io
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from clasp_cli.garments.ontology import CATEGORIES
from clasp_cli.io_utils import write_bytes_atomic
from clasp_cli.perception.channels import channel_layout, num_channels
from clasp_cli.perception.dataset.shards import DatasetError, manifest_specs, read_manifest, read_shard
from clasp_cli.perception.preprocess import DepthError, prepare_depth

CACHE_VERSION = 2  # bump whenever preprocess.py changes what the network sees


@dataclass
class FrameStore:
    inputs: np.ndarray  # (N, T, S, S) float16 network inputs
    uv: np.ndarray  # (N, T, C, 2) float32 pixels in the global channel layout (C = all descriptors)
    visible: np.ndarray  # (N, T, C) bool
    in_image: np.ndarray  # (N, T, C) bool: the channel belongs to the sample's category and lies inside
    category: np.ndarray  # (N,) int index into CATEGORIES

    def __len__(self) -> int:
        return int(self.inputs.shape[0])

    @property
    def frames(self) -> int:
        return int(self.inputs.shape[1])

    def subset(self, index: np.ndarray) -> FrameStore:
        return FrameStore(
            *(a[index] for a in (self.inputs, self.uv, self.visible, self.in_image, self.category))
        )


def _cache_key(specs: list) -> str:
    return hashlib.sha1(
        json.dumps([CACHE_VERSION, [(s.file, s.sequences) for s in specs]]).encode()
    ).hexdigest()[:12]


def split_cache_ready(root: str | Path, split: str) -> bool:
    """Whether `load_split(root, split)` would read the cache alone: the dataset is complete and its
    cache is the current one. Distributed training's other ranks wait for this while rank 0 makes the
    data and the cache, so that only one process writes them (and the others do not redo the fits)."""
    root = Path(root)
    try:
        manifest = read_manifest(root)
    except DatasetError:
        return False
    specs = manifest_specs(manifest, split)
    cache = root / f"cache-{split}.npz"
    if not manifest.get("stats", {}).get("complete", False) or not specs or not cache.is_file():
        return False
    try:
        with np.load(cache, allow_pickle=False) as data:  # lazy: reads the key member only
            return str(data["key"]) == _cache_key(specs)
    except Exception:  # a cache being replaced or damaged: not ready (yet)
        return False


def load_split(
    root: str | Path, split: str, limit: int | None = None, progress=None, use_cache: bool = True
) -> FrameStore:
    root = Path(root)
    manifest = read_manifest(root)
    specs = manifest_specs(manifest, split)
    if not specs:
        raise DatasetError(f"{root}: no shards of split {split!r}")
    key = _cache_key(specs)
    cache = root / f"cache-{split}.npz"
    if use_cache and cache.is_file():
        with np.load(cache, allow_pickle=False) as data:
            if str(data["key"]) == key:
                store = FrameStore(*(data[k] for k in ("inputs", "uv", "visible", "in_image", "category")))
                return store.subset(np.arange(min(limit, len(store)))) if limit else store
    layout = channel_layout()
    channels = num_channels()
    parts: list[FrameStore] = []
    for spec in specs:
        shard = read_shard(root / spec.file)
        depth = shard["depth"].astype(np.float32) / 1000.0
        n, t, h, w = depth.shape
        inputs = np.zeros((n, t, h, w), np.float16)
        for i in range(n):
            for j in range(t):
                try:
                    inputs[i, j] = prepare_depth(depth[i, j], size=h).input
                except DepthError:
                    pass  # a garment pushed out of view: an empty input, its keypoints unsupervised
        uv = np.zeros((n, t, channels, 2), np.float32)
        visible = np.zeros((n, t, channels), bool)
        in_image = np.zeros((n, t, channels), bool)
        sl = layout[spec.garment]
        uv[:, :, sl] = shard["uv"]
        inside = (shard["uv"] >= 0).all(-1) & (shard["uv"][..., 0] <= w - 1) & (shard["uv"][..., 1] <= h - 1)
        empty = inputs.reshape(n, t, -1).max(-1) == 0
        in_image[:, :, sl] = inside & ~empty[..., None]
        visible[:, :, sl] = shard["visible"] & in_image[:, :, sl]
        category = np.full(n, CATEGORIES.index(spec.garment), np.int64)
        parts.append(FrameStore(inputs, uv, visible, in_image, category))
        if progress is not None:
            progress(n)
    store = FrameStore(
        *(
            np.concatenate([getattr(p, f) for p in parts])
            for f in ("inputs", "uv", "visible", "in_image", "category")
        )
    )
    if use_cache:
        buffer = io.BytesIO()
        np.savez(
            buffer,
            key=np.array(key),
            inputs=store.inputs,
            uv=store.uv,
            visible=store.visible,
            in_image=store.in_image,
            category=store.category,
        )
        write_bytes_atomic(cache, buffer.getvalue())
    return store.subset(np.arange(min(limit, len(store)))) if limit else store
