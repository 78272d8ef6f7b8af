"""`clasp train pretrain` (MAE reconstruction) and `clasp train keypoints` (heatmap fine-tuning)."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import typer

from clasp_cli.commands._common import console, err_console, fail, print_json

if TYPE_CHECKING:  # typing only: the command imports torch when it runs, not when the CLI starts
    from clasp_cli.perception.model import ModelConfig
    from clasp_cli.perception.train.resume import Source

train_app = typer.Typer(
    help="Train the keypoint detector: MAE pre-training, then keypoint fine-tuning.", no_args_is_help=True
)


def _model_config(base: dict, **sizes):
    from clasp_cli.perception.model import ModelConfig

    values = base | {k: v for k, v in sizes.items() if v is not None}
    try:
        config = ModelConfig.from_dict(values)
        config.validate()
    except (TypeError, ValueError) as exc:
        raise fail(f"invalid model size: {exc}") from exc
    return config


_ARCH_HINT = (
    "a continued model keeps its architecture: drop the option, or train a new model without --resume-from"
)


def _continued_config(source: Source, data: Path, image_size: int, sizes: dict) -> ModelConfig:
    """The checkpoint's own model config, checked against what the command asks of it: the dataset's
    image size, any size option given, and the orientation head an orientation loss needs. A difference
    is an error that names the field (the weights would not fit, or would be silently reshaped)."""
    from clasp_cli.perception.model import ModelConfig

    stored = source.config.to_dict()
    asked = {k: v for k, v in sizes.items() if v is not None}
    why = {k: f"--{k.replace('_', '-')}" for k in asked} | {
        "image_size": f"the dataset {data} (its frames are {image_size} px)",
        "orientation_head": "--orientation-weight > 0 (it needs the orientation head)",
    }
    wanted = stored | asked | {"image_size": image_size}
    diff = [k for k in stored if stored[k] != wanted[k]]
    if diff:
        text = "; ".join(f"{k} is {stored[k]!r} in the checkpoint, {why[k]} asks {wanted[k]!r}" for k in diff)
        raise fail(f"{source.path}: architecture mismatch: {text}", _ARCH_HINT)
    return ModelConfig.from_dict(wanted)


def _read_spec(path: Path) -> dict:
    """A dataset spec file: a dataset's manifest.json, a checkpoint's NAME.meta.json, or the bare config."""
    import json

    from clasp_cli.perception.dataset.shards import DatasetError

    try:
        data = json.loads(path.read_text())
    except (OSError, json.JSONDecodeError) as exc:
        raise DatasetError(f"--data-spec {path}: not a readable JSON file: {exc}") from exc
    if isinstance(data, dict) and isinstance(data.get("config"), dict):
        data = data["config"]  # a manifest
    elif isinstance(data, dict) and isinstance(data.get("dataset_config"), dict):
        data = data["dataset_config"]  # checkpoint metadata
    if not isinstance(data, dict):
        raise DatasetError(f"--data-spec {path}: expected a JSON object")
    return data


def _dataset_spec(data_spec: Path | None, out: Path | None, source: Source | None) -> tuple[dict | None, str]:
    """The spec of the training data, and where it came from: --data-spec, the run's own state (a
    folder whose data was lost), or the checkpoint continued (its metadata, or its NAME.meta.json)."""
    if data_spec is not None:
        return _read_spec(data_spec), f"--data-spec {data_spec}"
    from clasp_cli.perception.train.loop import STATE

    state = out / STATE if out is not None else None
    if state is not None and state.is_file():
        from clasp_cli.perception.checkpoint import CheckpointError, load_checkpoint

        try:
            spec = load_checkpoint(state)["meta"].get("dataset_config")
        except CheckpointError:
            spec = None
        if isinstance(spec, dict):
            return spec, str(state)
    if source is not None:
        spec = source.dataset_config()
        if spec is not None:
            return spec, str(source.path)
    return None, ""


def _ensure_data(data: Path, out: Path, source: Source | None, data_spec: Path | None, workers: int) -> None:
    """Make the dataset where it is missing, complete it where it was interrupted: the same spec
    gives the same shards (each seeds from its index), so data need not survive with the run."""
    from clasp_cli.commands._common import note
    from clasp_cli.perception.dataset.generate import GenerateConfig, generate
    from clasp_cli.perception.dataset.shards import MANIFEST, DatasetError, read_manifest

    if (data / MANIFEST).exists():
        manifest = read_manifest(data)
        if manifest.get("stats", {}).get("complete", True):
            # Compared with the spec at hand (not a run's state.pt: loading it for a note is not worth it)
            spec, origin = _dataset_spec(data_spec, None, source)
            if spec is not None and spec != manifest["config"]:
                keys = sorted(
                    k for k in set(spec) | set(manifest["config"]) if spec.get(k) != manifest["config"].get(k)
                )
                note(
                    f"note: {data} was made with other settings than {origin}'s data ({', '.join(keys)}): "
                    f"training on {data} as it is"
                )
            return
        spec, origin = manifest["config"], str(data / MANIFEST)  # an interrupted generation: finish it
    else:
        spec, origin = _dataset_spec(data_spec, out, source)
    if spec is None:
        raise DatasetError(
            f"{data}: no dataset there, and no spec to make it from: make it with `clasp dataset generate`, "
            "or pass --data-spec (a manifest.json, or a checkpoint's .meta.json)"
        )
    config = GenerateConfig.from_dict(spec)
    total = config.train_sequences + config.val_sequences + config.test_sequences
    note(
        f"{data}: making the dataset from {origin}'s spec ({total} sequences, seed {config.seed}), "
        f"{workers} worker(s)"
    )
    stats = generate(data, config, workers=workers, resume=(data / MANIFEST).exists())
    note(f"{data}: {stats['made']} sequences made in {stats['seconds']:.0f}s")


def _run(
    stage: str,
    data: Path,
    out: Path,
    steps: int,
    minutes: float | None,
    resume: bool,
    threads: int,
    init: Path | None,
    json_out: bool,
    settings: dict,
    sizes: dict,
    device: str,
    resume_from: Path | None = None,
    data_spec: Path | None = None,
    data_workers: int = 1,
) -> None:
    import signal

    import torch

    from clasp_cli.commands._common import EXIT_USAGE
    from clasp_cli.perception.checkpoint import CheckpointError
    from clasp_cli.perception.dataset.loader import load_split, split_cache_ready
    from clasp_cli.perception.dataset.shards import DatasetError, read_manifest
    from clasp_cli.perception.train import distributed
    from clasp_cli.perception.train.config import TrainConfig
    from clasp_cli.perception.train.loop import TrainingError, train
    from clasp_cli.perception.train.resume import load_source

    rank = distributed.Rank.from_env()  # torchrun's variables; one process without them
    torch.set_num_threads(threads)
    import cv2

    cv2.setNumThreads(threads)  # the RANSAC/inpainting pre-processing, likewise
    if resume_from is not None and init is not None:
        raise fail(
            "--init and --resume-from exclude each other: the checkpoint continued holds the whole model",
            code=EXIT_USAGE,
        )
    log = err_console.print if rank.main else (lambda *_a, **_k: None)
    try:
        cfg = TrainConfig(stage=stage, steps=steps, **settings)
        source = load_source(resume_from, stage) if resume_from is not None else None
        if rank.main:
            _ensure_data(data, out, source, data_spec, data_workers)
        else:  # rank 0 makes the data and its cache; the others read them when they are whole
            distributed.wait_for_data(lambda: split_cache_ready(data, "train"))
        manifest = read_manifest(data)
        log(f"loading {data} ...")
        store = load_split(data, "train")
        val = load_split(data, "val") if stage == "keypoints" and rank.main else None  # rank 0 evaluates
    except (DatasetError, CheckpointError, TypeError, ValueError) as exc:
        raise fail(str(exc)) from exc
    frames = manifest["config"]["frames"]
    size = int(manifest["config"]["size"])
    if source is not None:
        model_cfg = _continued_config(source, data, size, sizes)
    else:
        base = {"max_frames": max(frames, cfg.frames), "image_size": size, "heatmap_size": size // 4}
        model_cfg = _model_config(base, **sizes)
    what = f"{rank.world} processes x {cfg.batch_size}" if rank.distributed else f"{cfg.batch_size}"
    log(
        f"{stage}: {len(store)} training sequences x {store.frames} frames; "
        f"{steps} steps of {what}, {threads} thread(s)"
    )

    say = err_console if json_out else console  # with --json, stdout holds the summary alone

    def report(record: dict) -> None:
        line = f"step {record['step']}"
        if "loss" in record:
            line += f"  loss {record['loss']:.4f}  lr {record['lr']:.2e}  {record['elapsed_s']:.0f}s"
        if "val" in record:
            v = record["val"]
            line += f"  val AKD {v['akd']:.2f}px AP8 {v['ap8']:.1f} AP4 {v['ap4']:.1f} AP2 {v['ap2']:.1f}"
        say.print(line)

    meta = {
        "dataset": str(data),
        "dataset_config": manifest["config"],  # so the data can be made again where it did not survive
        "train_sequences": len(store),
        "metres_per_pixel": manifest["config"].get("metres_per_pixel"),
    }
    try:
        device = distributed.setup(rank, device)
    except RuntimeError as exc:  # no GPU where --device cuda asked, a process group that cannot form
        raise fail(f"cannot train on {device}: {exc}") from exc
    try:
        summary = train(
            cfg,
            model_cfg,
            store,
            out,
            resume=resume,
            init=init,
            val_store=val,
            minutes=minutes,
            meta=meta,
            report=report,
            device=device,
            resume_from=resume_from,
            notify=lambda message: err_console.print(f"note: {message}", highlight=False),
        )
    except (TrainingError, CheckpointError) as exc:
        raise fail(str(exc)) from exc
    finally:
        distributed.teardown()
    if not rank.main:
        return
    if json_out:
        print_json(summary)
    if "interrupted" in summary:
        err_console.print(
            f"interrupted ({summary['interrupted']}) at step {summary['step']}/{steps}, state saved: "
            "run the same command again to continue"
        )
        raise typer.Exit(128 + int(signal.Signals[summary["interrupted"]]))
    if not json_out:
        state = "finished" if summary["finished"] else "paused (resume with --resume)"
        console.print(
            f"{state} at step {summary['step']}/{steps}, {summary['train_seconds']:.0f}s "
            f"of training; model: {summary['checkpoint']}"
        )


_DATA = typer.Option(..., "--data", help="Dataset folder from `clasp dataset generate`.")
_OUT = typer.Option(
    ..., "-o", "--output", "--out", help="Work folder: state.pt (resumable), log.jsonl, the model."
)
_STEPS = typer.Option(2000, help="Total optimisation steps of the run (a resumed run continues to it).")
_MINUTES = typer.Option(None, help="Stop after this many minutes (state saved; continue with --resume).")
_RESUME = typer.Option(False, "--resume", help="Continue the run in --out.")
_RESUME_FROM = typer.Option(
    None,
    "--resume-from",
    help="Continue from this checkpoint file into --out: a run's state.pt exactly, a released model "
    "(keypoints.pt, the shipped one) as fine-tuning from its step with a fresh optimizer. Re-running the "
    "same command continues the run in --out.",
)
_DATA_SPEC = typer.Option(
    None,
    "--data-spec",
    help="Where --data is missing, make it from this spec (a manifest.json or a checkpoint's .meta.json); "
    "by default from the spec that --resume-from's checkpoint or --out's state records.",
)
_DATA_WORKERS = typer.Option(1, help="Worker processes when the dataset has to be made.")
_SAVE_EVERY = typer.Option(
    100, help="Steps between saves of state.pt (an outright kill loses at most these)."
)
_THREADS = typer.Option(1, help="torch threads (1 leaves the other cores to others).")
_DEVICE = typer.Option("cpu", help="torch device: cpu, or cuda on a GPU machine.")


@train_app.command("pretrain")
def pretrain(
    data: Path = _DATA,
    out: Path = _OUT,
    steps: int = _STEPS,
    minutes: float | None = _MINUTES,
    resume: bool = _RESUME,
    resume_from: Path | None = _RESUME_FROM,
    threads: int = _THREADS,
    device: str = _DEVICE,
    save_every: int = _SAVE_EVERY,
    data_spec: Path | None = _DATA_SPEC,
    data_workers: int = _DATA_WORKERS,
    batch_size: int = typer.Option(16, help="Clips per optimisation step (per process under torchrun)."),
    lr: float = typer.Option(1e-3, help="AdamW learning rate."),
    seed: int = typer.Option(0, help="Seed of initialisation, masking and batch order."),
    frames: int = typer.Option(2, help="Frames per clip (1 = single-frame MAE)."),
    mask_ratio: float = typer.Option(0.75, help="Share of spacetime patches masked."),
    patch_size: int | None = typer.Option(None, help="ViT patch size in pixels (default: the model's)."),
    dim: int | None = typer.Option(None, help="Token width (default: the model's)."),
    depth: int | None = typer.Option(None, help="Transformer blocks (default: the model's)."),
    heads: int | None = typer.Option(None, help="Attention heads (default: the model's)."),
    json_out: bool = typer.Option(False, "--json", help="Print the run summary as JSON."),
) -> None:
    """Stage 1: spatiotemporal masked auto-encoding of depth clips. Resumable: --resume continues in -o.

    [bold]Examples[/]

      clasp train pretrain --data data/kp -o runs/pre --steps 500

      clasp train pretrain --data data/kp -o runs/pre --steps 2000 --minutes 30 --resume
    """
    if not 0.0 <= mask_ratio < 1.0:
        raise fail("--mask-ratio must be in [0, 1)")
    if save_every < 1:
        raise fail("--save-every must be >= 1")
    settings = {
        "batch_size": batch_size,
        "lr": lr,
        "seed": seed,
        "frames": frames,
        "mask_ratio": mask_ratio,
        "save_every": save_every,
    }
    sizes = {"patch_size": patch_size, "dim": dim, "depth": depth, "heads": heads}
    _run(
        "pretrain",
        data,
        out,
        steps,
        minutes,
        resume,
        threads,
        None,
        json_out,
        settings,
        sizes,
        device,
        resume_from=resume_from,
        data_spec=data_spec,
        data_workers=data_workers,
    )


@train_app.command("keypoints")
def keypoints(
    data: Path = _DATA,
    out: Path = _OUT,
    init: Path | None = typer.Option(
        None,
        help="MAE checkpoint (mae.pt) whose encoder starts the model; "
        "without it the model trains from scratch.",
    ),
    steps: int = _STEPS,
    minutes: float | None = _MINUTES,
    resume: bool = _RESUME,
    resume_from: Path | None = _RESUME_FROM,
    threads: int = _THREADS,
    device: str = _DEVICE,
    save_every: int = _SAVE_EVERY,
    data_spec: Path | None = _DATA_SPEC,
    data_workers: int = _DATA_WORKERS,
    batch_size: int = typer.Option(16, help="Clips per optimisation step (per process under torchrun)."),
    lr: float = typer.Option(1e-3, help="AdamW learning rate."),
    seed: int = typer.Option(0, help="Seed of initialisation, masking and batch order."),
    frames: int = typer.Option(1, help="Frames fed to the encoder (1 = single-frame detection)."),
    sigma: float = typer.Option(1.5, help="Target Gaussian sigma in heatmap cells."),
    peak_weight: float = typer.Option(20.0, help="Loss weight of the peak region (0 = plain MSE)."),
    orientation_weight: float = typer.Option(
        0.0, help="Weight of the auxiliary garment-orientation loss (0 = off; adds a 2-output head)."
    ),
    eval_every: int = typer.Option(500, help="Steps between validation passes (the best one is kept)."),
    patch_size: int | None = typer.Option(None, help="ViT patch size in pixels (default: the model's)."),
    dim: int | None = typer.Option(None, help="Token width (default: the model's)."),
    depth: int | None = typer.Option(None, help="Transformer blocks (default: the model's)."),
    heads: int | None = typer.Option(None, help="Attention heads (default: the model's)."),
    json_out: bool = typer.Option(False, "--json", help="Print the run summary as JSON."),
) -> None:
    """Stage 2: keypoint heatmaps on the (pre-trained) encoder. Resumable: --resume continues in -o,
    --resume-from continues a checkpoint file (the shipped one too); under torchrun, data-parallel
    (--batch-size per process, rank 0 writes).

    [bold]Examples[/]

      clasp train keypoints --data data/kp -o runs/ft --init runs/pre/mae.pt --steps 700

      clasp train keypoints --data data/kp -o runs/ft --steps 700 --device cuda --threads 8

      clasp train keypoints --data data/kp -o runs/ft2 --steps 1400 --resume-from runs/ft/keypoints.pt

      torchrun --nproc_per_node=4 -m clasp_cli train keypoints --data data/kp -o runs/ft --device cuda
    """
    settings = {
        "batch_size": batch_size,
        "lr": lr,
        "seed": seed,
        "frames": frames,
        "sigma": sigma,
        "peak_weight": peak_weight,
        "orientation_weight": orientation_weight,
        "eval_every": eval_every,
        "save_every": save_every,
    }
    if orientation_weight < 0:
        raise fail("--orientation-weight must be >= 0")
    if save_every < 1:
        raise fail("--save-every must be >= 1")
    sizes = {"patch_size": patch_size, "dim": dim, "depth": depth, "heads": heads}
    if init is not None and any(v is not None for v in sizes.values()):
        raise fail("model sizes come from --init; drop --patch-size/--dim/--depth/--heads")
    sizes["orientation_head"] = True if orientation_weight > 0 else None
    _run(
        "keypoints",
        data,
        out,
        steps,
        minutes,
        resume,
        threads,
        init,
        json_out,
        settings,
        sizes,
        device,
        resume_from=resume_from,
        data_spec=data_spec,
        data_workers=data_workers,
    )


def register(app: typer.Typer) -> None:
    app.add_typer(train_app, name="train")
