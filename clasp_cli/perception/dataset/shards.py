"""Sharded dataset files: one npz per shard (sequences of one garment instance) plus manifest.json.

Every file is written atomically (temporary file, fsync, rename), and the manifest is rewritten after
each finished shard, so an interrupted run leaves only whole shards behind and `--resume` redoes
exactly the missing ones. Shard arrays:
  depth    (N, T, H, W) uint16 millimetres, 0 = no return (as a real depth camera's PNG)
  uv       (N, T, K, 2) float32 pixel (u, v) of the category's K keypoints, ontology order
  visible  (N, T, K)    bool, the keypoint is seen (not covered by another layer) and in the image
  table_depth ()         float32 metres from the camera to the table plane
"""

from __future__ import annotations

import io
import json
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from clasp_cli.io_utils import write_bytes_atomic, write_text_atomic

MANIFEST = "manifest.json"
FORMAT = "clasp-keypoint-dataset"
VERSION = 1


class DatasetError(ValueError):
    """A dataset folder or shard that cannot be read or does not match what was asked."""


@dataclass(frozen=True)
class ShardSpec:
    """One unit of work and of storage: ``sequences`` sequences of one garment instance."""

    index: int
    garment: str
    variant: int
    split: str
    seed: int
    sequences: int

    @property
    def file(self) -> str:
        return f"shard-{self.index:05d}.npz"


def encode_shard(arrays: dict[str, np.ndarray]) -> bytes:
    """A shard's npz file as bytes. They depend on the arrays alone (zipfile dates each member
    1980-01-01), so the same seed makes the same file in whichever process or on whichever node (with
    the same numpy and zlib) it was made."""
    buffer = io.BytesIO()
    np.savez_compressed(buffer, **arrays)
    return buffer.getvalue()


def write_shard(root: Path, spec: ShardSpec, arrays: dict[str, np.ndarray] | bytes) -> None:
    """Write a shard atomically, from its arrays or from `encode_shard`'s bytes of them."""
    data = arrays if isinstance(arrays, bytes) else encode_shard(arrays)
    write_bytes_atomic(root / spec.file, data)


def read_shard(path: Path) -> dict[str, np.ndarray]:
    try:
        with np.load(path, allow_pickle=False) as data:
            return {key: data[key] for key in data.files}
    except Exception as exc:  # zipfile/ValueError/OSError: all mean an unusable shard
        raise DatasetError(f"{path}: unreadable shard ({type(exc).__name__}: {exc})") from exc


# Members every shard holds, with the sequence axis first where there is one
PER_SEQUENCE = ("depth", "uv", "visible", "program")
SHARD_MEMBERS = (*PER_SEQUENCE, "table_depth", "garment", "variant")


def shard_is_complete(root: Path, spec: ShardSpec) -> bool:
    """A shard counts as done when every member decodes (a corrupt `uv` once passed as complete) and the
    per-sequence members all hold the expected number of sequences."""
    path = root / spec.file
    if not path.is_file():
        return False
    try:
        with np.load(path, allow_pickle=False) as data:
            if not set(SHARD_MEMBERS) <= set(data.files):
                return False
            members = {key: data[key] for key in data.files}  # decodes each: a bad CRC raises here
    except Exception:
        return False
    return all(members[key].shape[:1] == (spec.sequences,) for key in PER_SEQUENCE)


def write_manifest(root: Path, config: dict[str, Any], done: list[ShardSpec], stats: dict[str, Any]) -> None:
    manifest = {
        "format": FORMAT,
        "version": VERSION,
        "config": config,
        "shards": [asdict(spec) | {"file": spec.file} for spec in sorted(done, key=lambda s: s.index)],
        "stats": stats,
    }
    write_text_atomic(root / MANIFEST, json.dumps(manifest, indent=1) + "\n")


def read_manifest(root: Path) -> dict[str, Any]:
    path = Path(root) / MANIFEST
    if not path.is_file():
        raise DatasetError(f"{root}: not a dataset folder (no {MANIFEST})")
    try:
        manifest = json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise DatasetError(f"{path}: not valid JSON: {exc}") from exc
    if manifest.get("format") != FORMAT or manifest.get("version") != VERSION:
        raise DatasetError(f"{path}: not a CLASP keypoint dataset manifest (version {VERSION})")
    return manifest


def manifest_specs(manifest: dict[str, Any], split: str | None = None) -> list[ShardSpec]:
    specs = []
    for row in manifest["shards"]:
        spec = ShardSpec(**{k: row[k] for k in ShardSpec.__dataclass_fields__})
        if split is None or spec.split == split:
            specs.append(spec)
    return specs
