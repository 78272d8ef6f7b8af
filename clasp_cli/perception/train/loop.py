"""One training loop for both stages, resumable: `state.pt` in the work folder holds the weights,
optimizer, step, elapsed time and every random generator's state, saved atomically every
``save_every`` steps, when a time budget (``minutes``) runs out and when SIGINT/SIGTERM arrives (at
the end of the step under way), so separate runs add up to one. A run killed outright loses the steps
since the last save, no more; the resumed run redoes them from the saved generators' states, and the
log's lines past that step are dropped so that no step is counted twice.

Deterministic for a given seed and thread count: batches come from a numpy Generator, masks from a
torch Generator, both restored on resume. `resume_from` continues another file (resume.py): a work
state exactly, a released checkpoint as fine-tuning with a fresh optimizer. Under torchrun the same
function runs on every rank (distributed.py): DDP averages the gradients, rank 0 alone writes.

What differs between the stages (model, batch, loss, checks, validation, export) is each stage's class in
STAGES; `train` checks the request, finds the starting point (`_starting_point`) and runs it (`_Run`).
"""

from __future__ import annotations

import json
import math
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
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
from clasp_cli.perception.train.distributed import Rank, agree_max, mean_over_ranks
from clasp_cli.perception.train.resume import (
    architecture_mismatch,
    checkpoint_kind,
    file_sha256,
    load_source,
    settings_mismatch,
)

STATE = "state.pt"
LOG = "log.jsonl"


class TrainingError(ValueError):
    """A training run that cannot start or resume as asked."""


def learning_rate(cfg: TrainConfig, step: int, origin: int = 0) -> float:
    """Linear warm-up, then cosine to 0 at ``cfg.steps``, over the steps from ``origin`` on (0, or the
    step of a released checkpoint that fine-tuning continues with a fresh optimizer)."""
    span = max(1, cfg.steps - origin)
    step -= origin
    warm = max(1, int(cfg.warmup * span))
    if step < warm:
        return cfg.lr * (step + 1) / warm
    progress = (step - warm) / max(1, span - warm)
    return cfg.lr * 0.5 * (1.0 + math.cos(math.pi * min(1.0, progress)))


def build_model(cfg: TrainConfig, model_cfg: ModelConfig) -> torch.nn.Module:
    return stage_of(cfg.stage).build(model_cfg)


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
            if sl.stop > model.config.num_keypoints:
                continue  # a garment card newer than the checkpoint: it has no channels to score
            found = (
                uv[row] if uv is not None else detector.clip_keypoints(data["input"][row].numpy(), category)
            )
            errors.add(category, found[sl], store.uv[s, t, sl], store.visible[s, t, sl])
    return errors


def _rng_state(rng: np.random.Generator) -> str:
    return json.dumps(rng.bit_generator.state)


def _set_rng_state(rng: np.random.Generator, text: str) -> None:
    rng.bit_generator.state = json.loads(text)


TIME_BUDGET = 1  # the stop code of a spent --minutes budget; a signal's code is its number (2, 15)


class _StopSignals:
    """SIGINT (Ctrl-C) and SIGTERM (`kill`, torchrun passing one on) ask for a stop: the step under way
    ends, the state is saved, the run returns as interrupted. A second SIGINT stops at once
    (KeyboardInterrupt), losing only the steps since the last save. Handlers can only be set from the
    main thread; elsewhere (a training thread of some host program) signals keep their old meaning."""

    def __init__(self) -> None:
        self.caught = 0
        self._previous: dict[int, Any] = {}

    def __enter__(self) -> _StopSignals:
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._previous[sig] = signal.signal(sig, self._handle)
        return self

    def _handle(self, signum: int, _frame: Any) -> None:
        if signum == signal.SIGINT and self.caught == signal.SIGINT:
            raise KeyboardInterrupt
        self.caught = self.caught or signum

    def __exit__(self, *_exc: object) -> None:
        for sig, handler in self._previous.items():
            signal.signal(sig, handler if handler is not None else signal.SIG_DFL)


class _LossModule(torch.nn.Module):
    """The model with its loss as `forward`: DDP synchronises gradients only for what runs through the
    wrapped module's forward, and the keypoint loss reads `forward_all`, not `forward`."""

    def __init__(
        self, model: torch.nn.Module, cfg: TrainConfig, mask_gen: torch.Generator, shard: tuple[int, int]
    ) -> None:
        super().__init__()
        self.model, self.cfg, self.mask_gen, self.shard = model, cfg, mask_gen, shard
        self.stage = stage_of(cfg.stage)

    def forward(self, batch: Any) -> torch.Tensor:
        return self.stage.loss(self, batch)


def _trim_log(path: Path, step: int) -> None:
    """Drop the log lines past ``step``: they were written after the last save, and the resumed run
    writes them again."""
    if not path.is_file():
        return
    from clasp_cli.io_utils import write_bytes_atomic

    lines = path.read_text().splitlines()
    kept = []
    for line in lines:
        try:
            if int(json.loads(line).get("step", 0)) <= step:
                kept.append(line)
        except (ValueError, AttributeError, TypeError):
            continue  # a line cut short by a kill: nothing to keep
    if len(kept) != len(lines):
        write_bytes_atomic(path, "".join(line + "\n" for line in kept).encode())


def _fresh_generators(seed: int, origin: int) -> tuple[np.random.Generator, torch.Generator]:
    """Batch and mask generators. Fine-tuning continued from a released checkpoint at step ``origin``
    takes generators of its own, so it does not replay the batches the checkpoint began with."""
    if origin == 0:
        return np.random.default_rng(seed), torch.Generator().manual_seed(seed + 1)
    words = np.random.SeedSequence([seed, origin]).generate_state(2)
    return np.random.default_rng(int(words[0])), torch.Generator().manual_seed(int(words[1]))


class _Stage:
    """What one training stage does its own way; train() runs the same loop for both (STAGES)."""

    name = ""
    export = ""  # the file the trained model is exported to, in the work folder
    half = False  # exported in half precision
    validates = False  # scores the model on the validation store every cfg.eval_every steps

    def check(self, cfg: TrainConfig, model_cfg: ModelConfig, store: FrameStore) -> None:
        """Raise TrainingError for settings this stage cannot train with."""

    def build(self, model_cfg: ModelConfig) -> torch.nn.Module:
        raise NotImplementedError

    def from_encoder(
        self, cfg: TrainConfig, model_cfg: ModelConfig, init: str | Path
    ) -> tuple[torch.nn.Module, ModelConfig, dict[str, Any]]:
        """A model whose encoder is a pre-trained MAE's (`--init`), its config and its lineage."""
        raise TrainingError("--init (a pre-trained encoder) applies to keypoint training")

    def batch(self, run: _Run, store: FrameStore) -> Any:
        """One training batch (this rank's share), on the run's device."""
        raise NotImplementedError

    def loss(self, runner: _LossModule, batch: Any) -> torch.Tensor:
        raise NotImplementedError

    def unused_parameters(self, cfg: TrainConfig, model_cfg: ModelConfig) -> bool:
        """Whether some parameters get no gradient (DDP must then look for them)."""
        return False


class _Pretrain(_Stage):
    """Masked-autoencoder reconstruction of spacetime clips."""

    name, export = "pretrain", "mae.pt"

    def check(self, cfg: TrainConfig, model_cfg: ModelConfig, store: FrameStore) -> None:
        if store.frames < cfg.frames:
            raise TrainingError(f"clips of {cfg.frames} frames asked, the dataset has {store.frames}")

    def build(self, model_cfg: ModelConfig) -> torch.nn.Module:
        return MaskedAutoencoder(model_cfg)

    def batch(self, run: _Run, store: FrameStore) -> Any:
        cfg = run.cfg
        return clip_batch(store, run.rng, cfg.batch_size, cfg.frames, run.rank.shard).to(run.device)

    def loss(self, runner: _LossModule, batch: Any) -> torch.Tensor:
        loss, _, _ = runner.model(batch, runner.cfg.mask_ratio, runner.mask_gen, runner.shard)
        return loss


class _Keypoints(_Stage):
    """Heatmap (and visibility, optionally orientation) fine-tuning, scored on the validation store."""

    name, export, half, validates = "keypoints", "keypoints.pt", True, True

    def check(self, cfg: TrainConfig, model_cfg: ModelConfig, store: FrameStore) -> None:
        if model_cfg.max_frames < cfg.frames:
            raise TrainingError("frames exceeds the model's max_frames")

    def build(self, model_cfg: ModelConfig) -> torch.nn.Module:
        return KeypointModel(model_cfg)

    def from_encoder(
        self, cfg: TrainConfig, model_cfg: ModelConfig, init: str | Path
    ) -> tuple[torch.nn.Module, ModelConfig, dict[str, Any]]:
        pre = load_checkpoint(init, kind="mae")
        encoder = {k[len("encoder.") :]: v for k, v in pre["state_dict"].items() if k.startswith("encoder.")}
        heads = ("heatmap_size", "head_channels", "stem_channels", "num_keypoints", "orientation_head")
        model_cfg = ModelConfig.from_dict(pre["config"].to_dict() | {k: getattr(model_cfg, k) for k in heads})
        model = build_model(cfg, model_cfg)
        load_into(model.encoder, encoder, init)
        return model, model_cfg, {"init": {"path": str(init), "meta": pre["meta"]}}

    def batch(self, run: _Run, store: FrameStore) -> Any:
        cfg, model_cfg = run.cfg, run.model_cfg
        seq, frame = sample_frames(store, run.rng, cfg.batch_size, run.rank.shard)
        size, sigma, occluded = model_cfg.heatmap_size, cfg.sigma, cfg.occluded_weight
        batch = keypoint_batch(store, seq, frame, model_cfg.stride, size, sigma, occluded, cfg.frames)
        return {k: v.to(run.device) for k, v in batch.items()}

    def loss(self, runner: _LossModule, batch: Any) -> torch.Tensor:
        return keypoint_loss(runner.model, batch, runner.cfg)

    def unused_parameters(self, cfg: TrainConfig, model_cfg: ModelConfig) -> bool:
        return bool(model_cfg.orientation_head) and cfg.orientation_weight <= 0  # a head with no loss


STAGES: dict[str, _Stage] = {stage.name: stage for stage in (_Pretrain(), _Keypoints())}


def stage_of(name: str) -> _Stage:
    if name not in STAGES:
        raise TrainingError(f"unknown training stage {name!r}; expected one of {', '.join(STAGES)}")
    return STAGES[name]


@dataclass
class _Start:
    """Where a run begins: step 0, a work state continued exactly (`restored`, its `extra`), or a
    released checkpoint fine-tuned from its step with a fresh optimizer."""

    model_cfg: ModelConfig
    rng: np.random.Generator
    mask_gen: torch.Generator
    restored_from: Path
    step: int = 0
    elapsed: float = 0.0
    origin: int = 0
    last_eval: Any = None
    lineage: dict[str, Any] = field(default_factory=dict)  # where the weights came from: init, resumed_from
    weights: tuple[dict[str, torch.Tensor], Path] | None = None
    restored: dict[str, Any] | None = None


def _continue_work_state(start: _Start, state_path: Path, kind: str, resume_from: str | Path | None) -> None:
    """The work folder's own state.pt: weights, optimizer and generators to continue exactly."""
    state = load_checkpoint(state_path, kind=kind)
    if resume_from is not None:
        recorded = state["meta"].get("resumed_from") or {}
        if recorded.get("sha256") != file_sha256(resume_from):
            raise TrainingError(
                f"{state_path.parent} holds a run that did not continue from {resume_from}: choose another "
                "--out (or continue that run with --resume and no --resume-from)"
            )
    start.model_cfg, start.restored = state["config"], state.get("extra") or {}
    if "optimizer" not in start.restored:
        raise TrainingError(f"{state_path}: holds no training state to resume (not a work checkpoint)")
    start.weights = (state["state_dict"], state_path)
    start.lineage = {k: state["meta"][k] for k in ("init", "resumed_from") if state["meta"].get(k)}


def _continue_checkpoint(
    start: _Start, cfg: TrainConfig, resume_from: str | Path, say: Callable[[str], None]
) -> None:
    """Another file (`--resume-from`): a work state continues exactly, a released checkpoint is
    fine-tuned from its step."""
    source = load_source(resume_from, cfg.stage)
    diff = architecture_mismatch(source.config, start.model_cfg)
    if diff:
        text = ", ".join(f"{name}: {old!r} in the checkpoint, {new!r} asked" for name, old, new in diff)
        raise TrainingError(f"{resume_from}: architecture mismatch ({text})")
    start.model_cfg = source.config
    start.weights = (source.state_dict, source.path)
    start.lineage = {
        "resumed_from": {
            "path": str(resume_from),
            "sha256": source.sha256,
            "step": source.step,
            "full_state": source.full_state,
        }
    } | ({"init": source.meta["init"]} if source.meta.get("init") else {})
    if source.full_state:
        start.restored, start.restored_from = source.extra, source.path
        return
    start.step = start.origin = source.step
    if cfg.steps <= start.step:
        raise TrainingError(
            f"{resume_from} is at step {start.step} already: --steps is the total, "
            f"e.g. --steps {start.step + 2000} for 2000 more"
        )
    start.rng, start.mask_gen = _fresh_generators(cfg.seed, start.origin)
    say(
        f"{resume_from}: weights and metadata only (no optimizer state): fine-tuning continues "
        f"from step {start.step} with a fresh AdamW and a fresh warm-up + cosine over steps "
        f"{start.step}-{cfg.steps}"
    )


def _restore_counters(start: _Start, cfg: TrainConfig, rank: Rank, say: Callable[[str], None]) -> None:
    """A work state's step, time and last score, once its settings are the ones asked now."""
    restored = start.restored
    assert restored is not None
    old = TrainConfig.from_dict(json.loads(restored["train_config"]))
    changed = settings_mismatch(old.schedule_free_dict(), cfg.schedule_free_dict())
    if changed:
        raise TrainingError(
            f"{start.restored_from}: --resume with other settings than the run it continues "
            f"({', '.join(f'{k}: {old.to_dict()[k]!r} then, {cfg.to_dict()[k]!r} now' for k in changed)})"
        )
    start.step, start.elapsed = int(restored["step"]), float(restored["elapsed"])
    start.origin = int(restored.get("origin", 0))
    start.last_eval = json.loads(restored.get("last_eval", "null"))
    if int(restored.get("world", 1)) != rank.world:
        say(
            f"continuing with {rank.world} process(es), the run had {restored.get('world', 1)}: the "
            "global batch changes, so it no longer repeats an uninterrupted run bit for bit"
        )
    say(f"continuing {start.restored_from} at step {start.step}/{cfg.steps}")


def _starting_point(
    cfg: TrainConfig,
    model_cfg: ModelConfig,
    state_path: Path,
    resume: bool,
    resume_from: str | Path | None,
    rank: Rank,
    say: Callable[[str], None],
) -> _Start:
    rng, mask_gen = _fresh_generators(cfg.seed, 0)
    start = _Start(model_cfg, rng, mask_gen, restored_from=state_path)
    if state_path.exists():
        if not resume and resume_from is None:
            raise TrainingError(
                f"{state_path.parent} holds a run already: pass --resume, or choose another --out"
            )
        _continue_work_state(start, state_path, checkpoint_kind(cfg.stage), resume_from)
    elif resume_from is not None:
        _continue_checkpoint(start, cfg, resume_from, say)
    if start.restored is not None:
        _restore_counters(start, cfg, rank, say)
    return start


class _Run:
    """The model, its optimizer and the counters of one run, from its starting point to its export."""

    def __init__(
        self,
        cfg: TrainConfig,
        start: _Start,
        init: str | Path | None,
        rank: Rank,
        work_dir: Path,
        device: str,
        meta: dict[str, Any] | None,
    ) -> None:
        self.cfg, self.stage, self.rank, self.device = cfg, stage_of(cfg.stage), rank, device
        self.work_dir, self.meta = work_dir, meta or {}
        self.step, self.elapsed, self.origin = start.step, start.elapsed, start.origin
        self.last_eval, self.lineage, self.model_cfg = start.last_eval, start.lineage, start.model_cfg
        self.rng, self.mask_gen = start.rng, start.mask_gen
        self.model = build_model(cfg, self.model_cfg)
        if start.weights is not None:
            load_into(self.model, start.weights[0], start.weights[1])
        elif init is not None:
            self.model, self.model_cfg, self.lineage = self.stage.from_encoder(cfg, self.model_cfg, init)
        self.model.to(device)
        self.optimizer = torch.optim.AdamW(self.model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
        if start.restored is not None:
            self.optimizer.load_state_dict(start.restored["optimizer"])
            torch.set_rng_state(start.restored["torch_rng"])
            self.mask_gen.set_state(start.restored["mask_rng"])
            _set_rng_state(self.rng, start.restored["numpy_rng"])
        self.log_path = work_dir / LOG
        if rank.main:
            _trim_log(self.log_path, self.step)
        self.runner: torch.nn.Module = _LossModule(self.model, cfg, self.mask_gen, rank.shard)
        if rank.distributed:
            from torch.nn.parallel import DistributedDataParallel

            self.runner = DistributedDataParallel(
                self.runner,
                device_ids=[torch.device(device).index] if device.startswith("cuda") else None,
                find_unused_parameters=self.stage.unused_parameters(cfg, self.model_cfg),
            )

    def save(self) -> None:
        """The work state (rank 0 writes it): enough to continue this run bit for bit."""
        if not self.rank.main:
            return
        extra = {
            "optimizer": self.optimizer.state_dict(),
            "step": self.step,
            "elapsed": self.elapsed,
            "origin": self.origin,
            "world": self.rank.world,
            "last_eval": json.dumps(self.last_eval),
            "train_config": json.dumps(self.cfg.to_dict()),
            "torch_rng": torch.get_rng_state(),
            "mask_rng": self.mask_gen.get_state(),
            "numpy_rng": _rng_state(self.rng),
        }
        kind = checkpoint_kind(self.cfg.stage)
        meta = self.meta | self.lineage
        save_checkpoint(
            self.work_dir / STATE, kind, self.model_cfg, self.model.state_dict(), meta, extra=extra
        )

    def _one_step(self, store: FrameStore) -> torch.Tensor:
        cfg, started = self.cfg, time.monotonic()
        for group in self.optimizer.param_groups:
            group["lr"] = learning_rate(cfg, self.step, self.origin)
        loss = self.runner(self.stage.batch(self, store))
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        torch.nn.utils.clip_grad_norm_(self.model.parameters(), 1.0)
        self.optimizer.step()
        self.step += 1
        self.elapsed += time.monotonic() - started
        return loss

    def steps(
        self,
        store: FrameStore,
        val_store: FrameStore | None,
        minutes: float | None,
        report: Callable[[dict[str, Any]], None] | None,
    ) -> int:
        """Train to cfg.steps; returns 0, or why it stopped early (TIME_BUDGET, a signal's number)."""
        cfg, rank = self.cfg, self.rank
        deadline = None if minutes is None else time.monotonic() + 60.0 * minutes
        stopped = 0
        self.model.train()
        running, count = 0.0, 0
        with _StopSignals() as signals:
            while self.step < cfg.steps:
                out_of_time = deadline is not None and time.monotonic() > deadline
                stopped = agree_max(signals.caught or (TIME_BUDGET if out_of_time else 0), self.device)
                if stopped:
                    break
                loss = self._one_step(store)
                running, count = running + float(loss.detach()), count + 1
                record: dict[str, Any] | None = None
                if self.step % 20 == 0 or self.step == cfg.steps:
                    record = {
                        "step": self.step,
                        "loss": mean_over_ranks(running / count, self.device),  # every rank's share
                        "lr": learning_rate(cfg, self.step - 1, self.origin),
                        "elapsed_s": round(self.elapsed, 1),
                    }
                    running, count = 0.0, 0
                if (
                    rank.main
                    and self.stage.validates
                    and val_store is not None
                    and (self.step % cfg.eval_every == 0 or self.step == cfg.steps)
                ):
                    scores = evaluate_store(self.model, val_store, cfg.frames, limit=cfg.eval_frames)
                    self.last_eval = scores.summary()["overall"]
                    self.model.train()
                    record = (record or {"step": self.step}) | {"val": self.last_eval}
                if record is not None and rank.main:
                    with self.log_path.open("a") as handle:
                        handle.write(json.dumps(record) + "\n")
                    if report is not None:
                        report(record)
                if self.step % cfg.save_every == 0:
                    self.save()
            self.save()
        return stopped

    def export(self, stopped: int) -> dict[str, Any]:
        """The trained model exported (rank 0 writes it) with the run's summary, which is returned."""
        cfg, rank = self.cfg, self.rank
        summary = (
            {
                "stage": cfg.stage,
                "step": self.step,
                "steps": cfg.steps,
                "finished": self.step >= cfg.steps,
                "train_seconds": round(self.elapsed, 1),
                "train_config": cfg.to_dict(),
                "processes": rank.world,
                "global_batch": cfg.batch_size * rank.world,
                "val": self.last_eval,
            }
            | ({"interrupted": signal.Signals(stopped).name} if stopped > TIME_BUDGET else {})
            | self.meta
            | self.lineage
        )
        export = self.work_dir / self.stage.export
        if rank.main:
            kind = checkpoint_kind(cfg.stage)
            save_checkpoint(
                export, kind, self.model_cfg, self.model.state_dict(), summary, half=self.stage.half
            )
        summary["checkpoint"] = str(export)
        return summary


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
    resume_from: str | Path | None = None,
    notify: Callable[[str], None] | None = None,
) -> dict[str, Any]:
    """Train until ``cfg.steps`` (or the time budget, or a stop signal) and export the model; returns
    the summary. ``resume_from``: a checkpoint file to continue into ``work_dir`` (module docstring);
    re-running with the same arguments continues the run in ``work_dir``. ``notify`` receives one-line
    notes (what was continued, and how). Under an initialised process group (torchrun) every rank
    calls this; ``cfg.batch_size`` is per rank, rank 0 alone writes files and reports."""
    rank = Rank.current()
    work_dir = Path(work_dir)
    state_path = work_dir / STATE

    def say(message: str) -> None:
        if notify is not None and rank.main:
            notify(message)

    stage_of(cfg.stage).check(cfg, model_cfg, train_store)
    if resume_from is not None and init is not None:
        raise TrainingError("--init and --resume-from exclude each other (the checkpoint holds the model)")
    if resume_from is not None and Path(resume_from).resolve() == state_path.resolve():
        resume, resume_from = True, None  # the run's own state: a plain --resume
    if rank.main:
        work_dir.mkdir(parents=True, exist_ok=True)

    torch.manual_seed(cfg.seed)
    start = _starting_point(cfg, model_cfg, state_path, resume, resume_from, rank, say)
    run = _Run(cfg, start, init, rank, work_dir, device, meta)
    stopped = run.steps(train_store, val_store, minutes, report)
    return run.export(stopped)


__all__ = ["CheckpointError", "TrainingError", "evaluate_store", "predict", "train"]
