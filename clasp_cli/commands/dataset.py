"""`clasp dataset generate` and `clasp dataset show`: the synthetic keypoint dataset."""

from __future__ import annotations

from pathlib import Path

import typer

from clasp_cli.commands._choices import GARMENTS, BackendName, ExecutorName, SplitName
from clasp_cli.commands._common import (
    BACKEND_HELP,
    EXIT_USAGE,
    check_backend_option,
    console,
    err_console,
    fail,
    print_json,
    quiet,
)
from clasp_cli.sim import DEFAULT_BACKEND

dataset_app = typer.Typer(
    help="Synthetic depth sequences with semantic keypoint labels.", no_args_is_help=True
)


@dataset_app.command("generate")
def generate(
    out: Path = typer.Argument(..., help="Dataset folder (shards + manifest.json)."),
    sequences: int = typer.Option(2000, help="Training sequences."),
    val_sequences: int = typer.Option(160, help="Validation sequences (held-out training garments)."),
    test_sequences: int = typer.Option(320, help="Test sequences (the garments' unseen test variants)."),
    frames: int = typer.Option(4, help="Frames per sequence (T)."),
    size: int = typer.Option(224, help="Image width and height in pixels."),
    per_shard: int = typer.Option(8, help="Sequences per shard file."),
    seed: int = typer.Option(0, help="Base seed: each sequence's seed derives from it and its index."),
    noise: float = typer.Option(1.0, help="Depth-sensor noise strength (0 = clean renders)."),
    categories: str = typer.Option(",".join(GARMENTS), help="Comma-separated garment categories."),
    upright_share: float = typer.Option(
        0.0, help="Share of sequences near the canonical pose (the rest take a uniform yaw)."
    ),
    upright_yaw: float = typer.Option(25.0, help="Yaw range of the near-canonical sequences, +- degrees."),
    physics_share: float = typer.Option(
        0.0, help="Share of sequences rendered from a cloth-simulator rollout (one per shard; seconds each)."
    ),
    backend: BackendName = typer.Option(
        DEFAULT_BACKEND, "--backend", help="Physics rollouts' " + BACKEND_HELP[0].lower() + BACKEND_HELP[1:]
    ),
    workers: int = typer.Option(1, help="Worker processes (the local executor)."),
    executor: ExecutorName = typer.Option(
        "local",
        "--executor",
        help="local (--workers processes) or ray (a task per shard on a Ray cluster; needs clasp\\[ray]). "
        "Both make the same shards.",
    ),
    ray_address: str | None = typer.Option(
        None, "--ray-address", help="Ray cluster to join (auto: the one `ray start` made here)."
    ),
    resume: bool = typer.Option(False, "--resume", help="Complete an interrupted dataset in OUT."),
    json_out: bool = typer.Option(False, "--json", help="Print the statistics as JSON."),
) -> None:
    """Generate depth sequences of garments being folded, crumpled, flattened and dragged.

    [bold]Examples[/]

      clasp dataset generate data/kp --sequences 800 --workers 2

      clasp dataset generate data/kp --resume

      clasp dataset generate data/kp --sequences 800 --executor ray --ray-address auto
    """
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    from clasp_cli.garments.ontology import canonical_garment
    from clasp_cli.perception.dataset.generate import GenerateConfig
    from clasp_cli.perception.dataset.generate import generate as run
    from clasp_cli.perception.dataset.shards import DatasetError

    backend = check_backend_option(backend)
    names = tuple(canonical_garment(c) or c for c in categories.split(",") if c.strip())
    unknown = [c for c in names if canonical_garment(c) is None]
    if unknown or not names:
        raise fail(f"unknown garment categories: {', '.join(unknown) or '(none given)'}", code=EXIT_USAGE)
    if min(sequences, val_sequences, test_sequences) < 0 or frames < 1 or per_shard < 1 or size < 32:
        raise fail("sequence counts must be >= 0, frames and --per-shard >= 1, --size >= 32", code=EXIT_USAGE)
    if not 0.0 <= upright_share <= 1.0 or not 0.0 <= upright_yaw <= 180.0 or not 0.0 <= physics_share <= 1.0:
        raise fail(
            "--upright-share and --physics-share must be in [0, 1], --upright-yaw in [0, 180]",
            code=EXIT_USAGE,
        )
    from clasp_cli.ray_executor import RayMissing, RayUnreachable, require_ray

    if executor == "ray":
        try:
            require_ray()  # before any work: a clear refusal, not a traceback halfway
        except RayMissing as exc:
            raise fail(str(exc), exc.hint) from None
    config = GenerateConfig(
        sequences,
        val_sequences,
        test_sequences,
        frames,
        size,
        per_shard,
        seed,
        noise,
        categories=names,
        upright_share=upright_share,
        upright_yaw=upright_yaw,
        physics_share=physics_share,
        physics_backend=backend,
    )
    total = sequences + val_sequences + test_sequences
    with Progress(
        TextColumn("generating" if executor == "local" else "generating (ray)"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeRemainingColumn(),
        console=err_console,
        transient=True,
        disable=quiet(),
    ) as bar:
        task = bar.add_task("sequences", total=total)
        try:
            stats = run(
                out,
                config,
                workers=workers,
                resume=resume,
                progress=lambda n, _: bar.advance(task, n),
                executor=executor,
                ray_address=ray_address,
            )
        except DatasetError as exc:
            raise fail(str(exc)) from exc
        except (RayMissing, RayUnreachable) as exc:
            raise fail(str(exc), exc.hint) from None
    if json_out:
        print_json(stats)
    else:
        console.print(
            f"{out}: {stats['sequences']} sequences in {stats['shards']} shards; made "
            f"{stats['made']} in {stats['seconds']:.1f}s "
            f"({stats['sequences_per_minute']:.0f} sequences/min, "
            f"{'ray' if executor == 'ray' else f'{workers} worker(s)'})"
        )


@dataset_app.command("show")
def show(
    path: Path = typer.Argument(..., help="Dataset folder."),
    index: int = typer.Option(0, "--index", "-i", help="Sequence index within the split."),
    split: SplitName = typer.Option("train", help="train, val or test."),
    output: Path = typer.Option(Path("sequence.png"), "--output", "-o", help="PNG to write."),
) -> None:
    """Write a PNG of one sequence: its depth frames with keypoints drawn and labelled.

    [bold]Examples[/]

      clasp dataset show data/kp --index 3 -o seq3.png

      clasp dataset show data/kp --split test --index 0
    """
    import cv2
    import numpy as np

    from clasp_cli.dsl.keypoints import Keypoint, KeypointSet
    from clasp_cli.garments.ontology import DESCRIPTORS
    from clasp_cli.perception.dataset.shards import DatasetError, manifest_specs, read_manifest, read_shard
    from clasp_cli.perception.overlay import write_png
    from clasp_cli.pictures import DepthScale, colour_bar, colour_depth, draw_keypoints

    try:
        specs = manifest_specs(read_manifest(path), split)
    except DatasetError as exc:
        raise fail(str(exc)) from exc
    total = sum(s.sequences for s in specs)
    if not 0 <= index < total:
        raise fail(f"--index {index} out of range: the {split} split has {total} sequences")
    for spec in specs:
        if index < spec.sequences:
            break
        index -= spec.sequences
    try:
        shard = read_shard(path / spec.file)
    except DatasetError as exc:
        raise fail(str(exc)) from exc
    names = DESCRIPTORS[spec.garment]
    panels = []
    frames = [shard["depth"][index, t].astype(np.float64) / 1000.0 for t in range(shard["depth"].shape[1])]
    scale = DepthScale.of(*[np.where(f > 0, f, np.nan) for f in frames])  # one scale for the sequence
    for t in range(shard["depth"].shape[1]):
        depth = shard["depth"][index, t].astype(np.float64) / 1000.0
        kps = KeypointSet(
            garment=spec.garment,
            image_size=(depth.shape[1], depth.shape[0]),
            keypoints={
                n: Keypoint(u=float(u), v=float(v), visible=bool(vis))
                for n, (u, v), vis in zip(
                    names, shard["uv"][index, t], shard["visible"][index, t], strict=True
                )
            },
        )
        upscaled = cv2.resize(colour_depth(depth, scale), None, fx=2, fy=2, interpolation=cv2.INTER_NEAREST)
        panels.append(draw_keypoints(upscaled, kps))
    strip = np.concatenate(panels, axis=1)
    write_png(output, np.hstack([strip, colour_bar(strip.shape[0], scale)]))  # one scale, one bar
    program = str(shard["program"][index]) if "program" in shard else "?"
    console.print(
        f"{output}: {spec.garment} variant {spec.variant} ({spec.split}), {program}, {len(panels)} frames"
    )


def register(app: typer.Typer) -> None:
    app.add_typer(dataset_app, name="dataset")
