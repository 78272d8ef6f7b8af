"""Continuing training from a checkpoint file (`clasp train ... --resume-from FILE`).

Two kinds of file can be continued:
- a work state (`state.pt` of a run folder): weights, optimizer, step, schedule and every random
  generator's state, so the run goes on exactly as `--resume` in its own folder would;
- a released checkpoint (`keypoints.pt`, the shipped `keypoints-default.pt`): weights and metadata
  only, so fine-tuning continues from its step with a fresh optimizer and a fresh warm-up + cosine
  over the added steps (there is no optimizer state to continue).

The dataset spec (the `config` of the dataset's manifest) travels in a checkpoint's metadata as
`dataset_config`, so the training data can be made again, deterministically, where the data folder did
not survive. Files released before that field existed carry it beside them in `NAME.meta.json`.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any

import torch

from clasp_cli.garments.ontology import CATEGORIES
from clasp_cli.perception.checkpoint import CheckpointError, load_checkpoint, widen_keypoint_state
from clasp_cli.perception.model import ModelConfig

SIDECAR_SUFFIX = ".meta.json"


def checkpoint_kind(stage: str) -> str:
    return "mae" if stage == "pretrain" else "keypoints"


def file_sha256(path: str | Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def sidecar_path(path: str | Path) -> Path:
    path = Path(path)
    return path.with_name(path.stem + SIDECAR_SUFFIX)


def sidecar_meta(path: str | Path) -> dict[str, Any]:
    """The metadata file beside a released checkpoint, or {} when there is none."""
    side = sidecar_path(path)
    if not side.is_file():
        return {}
    try:
        data = json.loads(side.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise CheckpointError(f"{side}: not a readable metadata file: {exc}") from exc
    if not isinstance(data, dict):
        raise CheckpointError(f"{side}: expected a JSON object")
    return data


@dataclass
class Source:
    """A checkpoint file to continue, read and validated."""

    path: Path
    config: ModelConfig
    state_dict: dict[str, torch.Tensor]
    meta: dict[str, Any]
    extra: dict[str, Any] | None  # the resumable state of a work checkpoint; None for a released file
    sha256: str

    @property
    def full_state(self) -> bool:
        return self.extra is not None and "optimizer" in self.extra

    @property
    def step(self) -> int:
        """The step the weights were trained to (0 when the file does not say)."""
        if self.full_state:
            return int(self.extra["step"])
        value = self.meta.get("step", 0)
        return int(value) if isinstance(value, int | float) else 0

    def dataset_config(self) -> dict[str, Any] | None:
        spec = self.meta.get("dataset_config") or sidecar_meta(self.path).get("dataset_config")
        return spec if isinstance(spec, dict) else None


def load_source(path: str | Path, stage: str) -> Source:
    path = Path(path)
    payload = load_checkpoint(path, kind=checkpoint_kind(stage))
    extra = payload.get("extra")
    config, state_dict = payload["config"], payload["state_dict"]
    if payload["kind"] == "keypoints" and len(payload["categories"]) < len(CATEGORIES):
        # Made before newer garment cards: grow the head so fine-tuning learns their channels too.
        config, state_dict = widen_keypoint_state(config, state_dict, payload["categories"])
        extra = None  # optimizer state of the narrower head does not fit the wider one
    return Source(
        path=path,
        config=config,
        state_dict=state_dict,
        meta=dict(payload.get("meta") or {}),
        extra=extra if isinstance(extra, dict) else None,
        sha256=file_sha256(path),
    )


def architecture_mismatch(stored: ModelConfig, wanted: ModelConfig) -> list[tuple[str, Any, Any]]:
    """(field, stored value, wanted value) for every model-config field that differs."""
    return [
        (f.name, getattr(stored, f.name), getattr(wanted, f.name))
        for f in fields(ModelConfig)
        if getattr(stored, f.name) != getattr(wanted, f.name)
    ]


def settings_mismatch(old: dict[str, Any], new: dict[str, Any]) -> list[str]:
    """Names of the training settings that differ between two `schedule_free_dict`s."""
    return sorted(k for k in set(old) | set(new) if old.get(k) != new.get(k))
