"""Checkpoint files: weights plus everything needed to rebuild and trust them.

A checkpoint is a plain dict of tensors, strings and numbers, so it loads with
``torch.load(weights_only=True)`` (no pickled code runs). It records the model config, the descriptor
lists of every category in channel order, and training metadata. Loading checks all of it: a file that
is not a checkpoint, of another kind, or trained for other descriptors is refused with a clear message.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import torch

from clasp_cli.garments.ontology import DESCRIPTORS
from clasp_cli.io_utils import write_bytes_atomic
from clasp_cli.perception.errors import CheckpointError  # defined without torch; re-exported here
from clasp_cli.perception.model.config import ModelConfig

FORMAT = "clasp-keypoint-checkpoint"
VERSION = 1
KINDS = ("mae", "keypoints")


def current_descriptors() -> dict[str, list[str]]:
    return {category: list(names) for category, names in DESCRIPTORS.items()}


def save_checkpoint(
    path: str | Path,
    kind: str,
    config: ModelConfig,
    state_dict: dict[str, torch.Tensor],
    meta: dict[str, Any] | None = None,
    half: bool = False,
    extra: dict[str, Any] | None = None,
) -> None:
    """Write atomically. ``half`` stores floating weights as fp16 (the shipped file); ``extra`` holds
    resumable training state (optimizer, RNG states, step) in work checkpoints."""
    if kind not in KINDS:
        raise ValueError(f"unknown checkpoint kind {kind!r}")
    weights = {
        name: (t.detach().cpu().half() if half and t.is_floating_point() else t.detach().cpu().clone())
        for name, t in state_dict.items()
    }
    payload = {
        "format": FORMAT,
        "version": VERSION,
        "kind": kind,
        "config": config.to_dict(),
        "descriptors": current_descriptors(),
        "meta": dict(meta or {}),
        "state_dict": weights,
    }
    if extra:
        payload["extra"] = extra
    buffer = io.BytesIO()
    torch.save(payload, buffer)
    write_bytes_atomic(path, buffer.getvalue())


def load_checkpoint(path: str | Path, kind: str | None = None) -> dict[str, Any]:
    """Read and validate; returns the payload with ``config`` as a ModelConfig and fp32 weights."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"{path}: no such checkpoint file")
    try:
        payload = torch.load(path, map_location="cpu", weights_only=True)
    except Exception as exc:  # torch raises many types for a damaged file; all mean the same here
        raise CheckpointError(
            f"{path}: not a readable checkpoint (corrupt or truncated file?): {type(exc).__name__}"
        ) from exc
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise CheckpointError(f"{path}: not a CLASP keypoint checkpoint")
    if payload.get("version") != VERSION:
        raise CheckpointError(f"{path}: checkpoint version {payload.get('version')}, expected {VERSION}")
    if kind is not None and payload.get("kind") != kind:
        raise CheckpointError(f"{path}: a {payload.get('kind')!r} checkpoint, expected {kind!r}")
    stored = payload.get("descriptors")
    if not _is_prefix(stored):
        raise CheckpointError(
            f"{path}: trained for other keypoint descriptors than the garment ontology's "
            f"(the heatmap channels would be misread; {_descriptor_diff(stored)}); "
            "retrain it with `clasp train keypoints`"
        )
    # A checkpoint made before newer garment cards serves the categories it was trained for: their
    # channels come first and keep their places (cards append, never reorder).
    payload["categories"] = tuple(stored)
    try:
        payload["config"] = ModelConfig.from_dict(payload["config"])
        payload["config"].validate()
    except (KeyError, TypeError, ValueError) as exc:
        raise CheckpointError(f"{path}: invalid model config: {exc}") from exc
    payload["state_dict"] = {
        name: t.float() if t.is_floating_point() else t for name, t in payload["state_dict"].items()
    }
    return payload


def _is_prefix(stored: Any) -> bool:
    """Whether `stored` lists the ontology's first categories with exactly their descriptors, in order."""
    current = current_descriptors()
    if not isinstance(stored, dict) or not stored or list(stored) != list(current)[: len(stored)]:
        return False
    return all(stored[category] == current[category] for category in stored)


def widen_keypoint_state(
    config: ModelConfig, state_dict: dict[str, torch.Tensor], categories: tuple[str, ...]
) -> tuple[ModelConfig, dict[str, torch.Tensor]]:
    """A keypoint model trained for the first `categories` grown to every category of the ontology.

    The output layer holds a heatmap and a visibility channel per keypoint; the old ones keep their
    places, and each new keypoint starts from the channel of the same descriptor on the nearest
    garment that has one (the card's `neighbours`, then every trained category), or from zero, so
    that fine-tuning starts from shapes the network already knows ("left waist" of the shorts from
    the trousers'). Returns the new config and weights; the input is not modified.
    """
    from dataclasses import replace

    from clasp_cli.garments.ontology import CARDS
    from clasp_cli.perception.channels import channel_layout, num_channels

    old_k, new_k = config.num_keypoints, num_channels()
    if new_k == old_k:
        return config, state_dict
    layout = channel_layout()
    weight, bias = state_dict["head.out.weight"], state_dict["head.out.bias"]
    grown_w = weight.new_zeros((2 * new_k, *weight.shape[1:]))
    grown_b = bias.new_zeros(2 * new_k)
    source_rows = list(range(old_k))
    target_rows = list(range(old_k))
    for category, names in current_descriptors().items():
        if category in categories:
            continue
        donors = [c for c in (*CARDS[category].neighbours, *categories) if c in categories]
        for i, name in enumerate(names):
            donor = next((c for c in donors if name in current_descriptors()[c]), None)
            if donor is not None:
                source_rows.append(layout[donor].start + current_descriptors()[donor].index(name))
                target_rows.append(layout[category].start + i)
    for src, dst in zip(source_rows, target_rows, strict=True):
        for offset_old, offset_new in ((0, 0), (old_k, new_k)):  # heatmap rows, then visibility rows
            grown_w[dst + offset_new] = weight[src + offset_old]
            grown_b[dst + offset_new] = bias[src + offset_old]
    grown = dict(state_dict)
    grown["head.out.weight"], grown["head.out.bias"] = grown_w, grown_b
    return replace(config, num_keypoints=new_k), grown


def _descriptor_diff(stored: Any) -> str:
    if not isinstance(stored, dict):
        return "no descriptor lists stored"
    current = current_descriptors()
    for category in sorted(set(stored) | set(current)):
        if stored.get(category) != current.get(category):
            return f"{category}: checkpoint {stored.get(category)} vs ontology {current.get(category)}"
    return ""


def load_into(module: torch.nn.Module, state_dict: dict[str, torch.Tensor], path: str | Path) -> None:
    """load_state_dict with shape/key errors turned into CheckpointError."""
    try:
        module.load_state_dict(state_dict, strict=True)
    except RuntimeError as exc:
        first = str(exc).splitlines()[0] if str(exc) else "mismatch"
        raise CheckpointError(f"{path}: weights do not fit the model: {first}") from exc
