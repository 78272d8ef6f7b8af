"""`clasp train pretrain` (MAE reconstruction) and `clasp train keypoints` (heatmap fine-tuning)."""

from __future__ import annotations

from pathlib import Path

import typer

from clasp_cli.commands._common import console, err_console, fail, print_json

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
) -> None:
    import torch

    from clasp_cli.perception.checkpoint import CheckpointError
    from clasp_cli.perception.dataset.loader import load_split
    from clasp_cli.perception.dataset.shards import DatasetError, read_manifest
    from clasp_cli.perception.train.config import TrainConfig
    from clasp_cli.perception.train.loop import TrainingError, train

    torch.set_num_threads(threads)
    import cv2

    cv2.setNumThreads(threads)  # the RANSAC/inpainting pre-processing, likewise
    try:
        manifest = read_manifest(data)
        cfg = TrainConfig(stage=stage, steps=steps, **settings)
        err_console.print(f"loading {data} ...")
        store = load_split(data, "train")
        val = load_split(data, "val") if stage == "keypoints" else None
    except (DatasetError, TypeError, ValueError) as exc:
        raise fail(str(exc)) from exc
    frames = manifest["config"]["frames"]
    size = int(manifest["config"]["size"])
    base = {"max_frames": max(frames, cfg.frames), "image_size": size, "heatmap_size": size // 4}
    model_cfg = _model_config(base, **sizes)
    err_console.print(
        f"{stage}: {len(store)} training sequences x {store.frames} frames; "
        f"{steps} steps of {cfg.batch_size}, {threads} thread(s)"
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
        "train_sequences": len(store),
        "metres_per_pixel": manifest["config"].get("metres_per_pixel"),
    }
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
        )
    except (TrainingError, CheckpointError) as exc:
        raise fail(str(exc)) from exc
    if json_out:
        print_json(summary)
    else:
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
_THREADS = typer.Option(1, help="torch threads (1 leaves the other cores to others).")
_DEVICE = typer.Option("cpu", help="torch device: cpu, or cuda on a GPU machine.")


@train_app.command("pretrain")
def pretrain(
    data: Path = _DATA,
    out: Path = _OUT,
    steps: int = _STEPS,
    minutes: float | None = _MINUTES,
    resume: bool = _RESUME,
    threads: int = _THREADS,
    device: str = _DEVICE,
    batch_size: int = typer.Option(16, help="Clips per optimisation step."),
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
    settings = {"batch_size": batch_size, "lr": lr, "seed": seed, "frames": frames, "mask_ratio": mask_ratio}
    sizes = {"patch_size": patch_size, "dim": dim, "depth": depth, "heads": heads}
    _run("pretrain", data, out, steps, minutes, resume, threads, None, json_out, settings, sizes, device)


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
    threads: int = _THREADS,
    device: str = _DEVICE,
    batch_size: int = typer.Option(16, help="Clips per optimisation step."),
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
    """Stage 2: keypoint heatmaps on the (pre-trained) encoder. Resumable: --resume continues in -o.

    [bold]Examples[/]

      clasp train keypoints --data data/kp -o runs/ft --init runs/pre/mae.pt --steps 700

      clasp train keypoints --data data/kp -o runs/ft --steps 700 --device cuda --threads 8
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
    }
    if orientation_weight < 0:
        raise fail("--orientation-weight must be >= 0")
    sizes = {"patch_size": patch_size, "dim": dim, "depth": depth, "heads": heads}
    if init is not None and any(v is not None for v in sizes.values()):
        raise fail("model sizes come from --init; drop --patch-size/--dim/--depth/--heads")
    sizes["orientation_head"] = True if orientation_weight > 0 else None
    _run("keypoints", data, out, steps, minutes, resume, threads, init, json_out, settings, sizes, device)


def register(app: typer.Typer) -> None:
    app.add_typer(train_app, name="train")
