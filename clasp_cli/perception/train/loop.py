"""One training loop for both stages, resumable: `state.pt` in the work folder holds the weights,
optimizer, step, elapsed time and every random generator's state, saved atomically every
``save_every`` steps and when a time budget (``minutes``) runs out, so separate runs add up to one.

Deterministic for a given seed and thread count: batches come from a numpy Generator, masks from a
torch Generator, both restored on resume.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch.nn import functional as F

from clasp_cli.perception.checkpoint import CheckpointError, load_checkpoint, load_into, save_checkpoint
from clasp_cli.perception.dataset.loader import FrameStore
from clasp_cli.perception.heatmaps import peak_weighted_mse
from clasp_cli.perception.inference import predict
from clasp_cli.perception.metrics import KeypointErrors
from clasp_cli.perception.model import KeypointModel, MaskedAutoencoder, ModelConfig
from clasp_cli.perception.train.batches import clip_batch, keypoint_batch, sample_frames
from clasp_cli.perception.train.config import TrainConfig

STATE = "state.pt"
LOG = "log.jsonl"


class TrainingError(ValueError):
    """A training run that cannot start or resume as asked."""


def exported_name(stage: str) -> str:
    return "mae.pt" if stage == "pretrain" else "keypoints.pt"


def learning_rate(cfg: TrainConfig, step: int) -> float:
    warm = max(1, int(cfg.warmup * cfg.steps))
    if step < warm:
        return cfg.lr * (step + 1) / warm
    progress = (step - warm) / max(1, cfg.steps - warm)
    return cfg.lr * 0.5 * (1.0 + math.cos(math.pi * min(1.0, progress)))


def build_model(cfg: TrainConfig, model_cfg: ModelConfig) -> torch.nn.Module:
    return MaskedAutoencoder(model_cfg) if cfg.stage == "pretrain" else KeypointModel(model_cfg)


def keypoint_loss(model: KeypointModel, batch: dict[str, torch.Tensor], cfg: TrainConfig) -> torch.Tensor:
    heat, vis, orientation = model.forward_all(batch["input"])
    loss = peak_weighted_mse(heat, batch["target"], batch["weight"], cfg.peak_weight)
    size = heat.shape[-1]
    cell = batch["xy"].round().long().clamp(0, size - 1)
    index = (cell[..., 1] * size + cell[..., 0]).unsqueeze(-1)
    logits = vis.flatten(2).gather(-1, index).squeeze(-1)
    mask = batch["in_image"].float()
    bce = F.binary_cross_entropy_with_logits(logits, batch["visible"].float(), reduction="none")
    loss = loss + cfg.visibility_weight * (bce * mask).sum() / mask.sum().clamp_min(1)
    if orientation is not None and cfg.orientation_weight > 0:
        oriented = batch["oriented"].float()
        squared = ((orientation - batch["orientation"]) ** 2).sum(-1)
        loss = loss + cfg.orientation_weight * (squared * oriented).sum() / oriented.sum().clamp_min(1)
    return loss


def evaluate_store(
    model: KeypointModel,
    store: FrameStore,
    frames: int = 1,
    batch: int = 32,
    limit: int | None = None,
    detector: Any = None,
) -> KeypointErrors:
    """Errors over visible ground-truth keypoints of every frame (or the first ``limit`` frames).

    `detector`: a Detector whose `clip_keypoints` (its pose search, where it applies) names each clip's
    keypoints instead of the network's plain prediction: the score of the detector as `detect` runs it."""
    from clasp_cli.garments.ontology import CATEGORIES
    from clasp_cli.perception.channels import channel_layout

    layout = channel_layout()
    model.eval()
    pairs = [(s, t) for s in range(len(store)) for t in range(store.frames)]
    if limit is not None:
        pairs = pairs[:limit]
    errors = KeypointErrors()
    for start in range(0, len(pairs), batch):
        chunk = np.array(pairs[start : start + batch])
        data = keypoint_batch(
            store, chunk[:, 0], chunk[:, 1], model.config.stride, model.config.heatmap_size, 1.0, 0.0, frames
        )
        uv = None if detector is not None else predict(model, data["input"])[0]
        for row, (s, t) in enumerate(chunk):
            category = CATEGORIES[int(store.category[s])]
            sl = layout[category]
            found = (
                uv[row] if uv is not None else detector.clip_keypoints(data["input"][row].numpy(), category)
            )
            errors.add(category, found[sl], store.uv[s, t, sl], store.visible[s, t, sl])
    return errors


def _rng_state(rng: np.random.Generator) -> str:
    return json.dumps(rng.bit_generator.state)


def _set_rng_state(rng: np.random.Generator, text: str) -> None:
    rng.bit_generator.state = json.loads(text)


def train(
    cfg: TrainConfig,
    model_cfg: ModelConfig,
    train_store: FrameStore,
    work_dir: str | Path,
    resume: bool = False,
    init: str | Path | None = None,
    val_store: FrameStore | None = None,
    minutes: float | None = None,
    meta: dict[str, Any] | None = None,
    report: Callable[[dict[str, Any]], None] | None = None,
    device: str = "cpu",
) -> dict[str, Any]:
    """Train until ``cfg.steps`` (or the time budget) and export the model; returns the summary."""
    work_dir = Path(work_dir)
    work_dir.mkdir(parents=True, exist_ok=True)
    state_path = work_dir / STATE
    if cfg.stage == "keypoints" and model_cfg.max_frames < cfg.frames:
        raise TrainingError("frames exceeds the model's max_frames")
    if cfg.stage == "pretrain" and train_store.frames < cfg.frames:
        raise TrainingError(f"clips of {cfg.frames} frames asked, the dataset has {train_store.frames}")

    torch.manual_seed(cfg.seed)
    rng = np.random.default_rng(cfg.seed)
    mask_gen = torch.Generator().manual_seed(cfg.seed + 1)
    step, elapsed, init_meta = 0, 0.0, None

    if state_path.exists():
        if not resume:
            raise TrainingError(f"{work_dir} holds a run already: pass --resume, or choose another --out")
        state = load_checkpoint(state_path)
        extra = state.get("extra", {})
        old = TrainConfig.from_dict(json.loads(extra["train_config"]))
        if old.schedule_free_dict() != cfg.schedule_free_dict():
            raise TrainingError(f"{work_dir}: --resume with other settings than the run it continues")
        model_cfg = state["config"]
        model = build_model(cfg, model_cfg)
        load_into(model, state["state_dict"], state_path)
        step, elapsed = int(extra["step"]), float(extra["elapsed"])
        init_meta = state["meta"].get("init")
    else:
        model = build_model(cfg, model_cfg)
        if init is not None:
            if cfg.stage != "keypoints":
                raise TrainingError("--init (a pre-trained encoder) applies to keypoint training")
            pre = load_checkpoint(init, kind="mae")
            encoder = {
                k[len("encoder.") :]: v for k, v in pre["state_dict"].items() if k.startswith("encoder.")
            }
            enc_cfg = pre["config"]
            model_cfg = ModelConfig.from_dict(
                enc_cfg.to_dict()
                | {
                    k: getattr(model_cfg, k)
                    for k in (
                        "heatmap_size",
                        "head_channels",
                        "stem_channels",
                        "num_keypoints",
                        "orientation_head",
                    )
                }
            )
            model = build_model(cfg, model_cfg)
            load_into(model.encoder, encoder, init)
            init_meta = {"path": str(init), "meta": pre["meta"]}
    model.to(device)
    optimizer = torch.optim.AdamW(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    if state_path.exists() and resume:
        optimizer.load_state_dict(state["extra"]["optimizer"])
        torch.set_rng_state(state["extra"]["torch_rng"])
        mask_gen.set_state(state["extra"]["mask_rng"])
        _set_rng_state(rng, state["extra"]["numpy_rng"])

    def save() -> None:
        extra = {
            "optimizer": optimizer.state_dict(),
            "step": step,
            "elapsed": elapsed,
            "train_config": json.dumps(cfg.to_dict()),
            "torch_rng": torch.get_rng_state(),
            "mask_rng": mask_gen.get_state(),
            "numpy_rng": _rng_state(rng),
        }
        save_checkpoint(
            state_path,
            "mae" if cfg.stage == "pretrain" else "keypoints",
            model_cfg,
            model.state_dict(),
            {"init": init_meta} if init_meta else {},
            extra=extra,
        )

    log_path = work_dir / LOG
    deadline = None if minutes is None else time.monotonic() + 60.0 * minutes
    last_eval: dict[str, Any] | None = None
    model.train()
    running, count = 0.0, 0
    while step < cfg.steps:
        if deadline is not None and time.monotonic() > deadline:
            break
        started = time.monotonic()
        for group in optimizer.param_groups:
            group["lr"] = learning_rate(cfg, step)
        if cfg.stage == "pretrain":
            clip = clip_batch(train_store, rng, cfg.batch_size, cfg.frames).to(device)
            loss, _, _ = model(clip, cfg.mask_ratio, mask_gen)
        else:
            seq, frame = sample_frames(train_store, rng, cfg.batch_size)
            batch = keypoint_batch(
                train_store,
                seq,
                frame,
                model_cfg.stride,
                model_cfg.heatmap_size,
                cfg.sigma,
                cfg.occluded_weight,
                cfg.frames,
            )
            batch = {k: v.to(device) for k, v in batch.items()}
            loss = keypoint_loss(model, batch, cfg)
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(model.parameters(), 1.0)
        optimizer.step()
        step += 1
        elapsed += time.monotonic() - started
        running, count = running + float(loss.detach()), count + 1
        record: dict[str, Any] | None = None
        if step % 20 == 0 or step == cfg.steps:
            record = {
                "step": step,
                "loss": running / count,
                "lr": learning_rate(cfg, step - 1),
                "elapsed_s": round(elapsed, 1),
            }
            running, count = 0.0, 0
        if (
            cfg.stage == "keypoints"
            and val_store is not None
            and (step % cfg.eval_every == 0 or step == cfg.steps)
        ):
            last_eval = evaluate_store(model, val_store, cfg.frames, limit=cfg.eval_frames).summary()[
                "overall"
            ]
            model.train()
            record = (record or {"step": step}) | {"val": last_eval}
        if record is not None:
            with log_path.open("a") as handle:
                handle.write(json.dumps(record) + "\n")
            if report is not None:
                report(record)
        if step % cfg.save_every == 0:
            save()
    save()
    summary = (
        {
            "stage": cfg.stage,
            "step": step,
            "steps": cfg.steps,
            "finished": step >= cfg.steps,
            "train_seconds": round(elapsed, 1),
            "train_config": cfg.to_dict(),
            "val": last_eval,
        }
        | ({"init": init_meta} if init_meta else {})
        | (meta or {})
    )
    export = work_dir / exported_name(cfg.stage)
    save_checkpoint(
        export,
        "mae" if cfg.stage == "pretrain" else "keypoints",
        model_cfg,
        model.state_dict(),
        summary,
        half=cfg.stage == "keypoints",
    )
    summary["checkpoint"] = str(export)
    return summary


__all__ = ["CheckpointError", "TrainingError", "evaluate_store", "predict", "train"]
