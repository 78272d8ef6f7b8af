"""`clasp eval keypoints`: AKD and AP@8/4/2 of a checkpoint on a dataset split (Table I's metrics)."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from clasp_cli.commands._choices import SplitName
from clasp_cli.commands._common import console, fail, print_json

eval_app = typer.Typer(help="Evaluate components on held-out data.", no_args_is_help=True)


@eval_app.command("keypoints")
def keypoints(
    data: Path | None = typer.Option(
        None, "--data", help="Dataset folder from `clasp dataset generate` (or --coco for your own frames)."
    ),
    coco: Path | None = typer.Option(
        None,
        "--coco",
        help="A COCO keypoints file of your own labelled depth frames (categories named after the garments, "
        "keypoints after their descriptors; images .npy metres or 16-bit PNG mm).",
    ),
    images: Path | None = typer.Option(
        None, "--images", help="--coco: the folder the file names are relative to (default: the file's)."
    ),
    depth_scale: float = typer.Option(0.001, help="--coco: metres per unit of integer depth (PNG)."),
    checkpoint: Path | None = typer.Option(None, help="Keypoint checkpoint (default: the shipped one)."),
    split: SplitName = typer.Option("test", help="train, val or test (test = unseen garment shapes)."),
    limit: int | None = typer.Option(None, help="Evaluate only the first N sequences."),
    json_path: Path | None = typer.Option(None, "--json-out", help="Also write the results as JSON here."),
    as_json: bool = typer.Option(False, "--json", help="Print the results as JSON instead of the table."),
    threads: int = typer.Option(1, help="torch threads."),
    pose_search: bool = typer.Option(
        True,
        "--pose-search/--no-pose-search",
        help="Score the detector as `detect` runs it (with its pose search), or without it.",
    ),
    silhouette_names: bool = typer.Option(
        True,
        "--silhouette-names/--no-silhouette-names",
        help="On a flat garment, take misnamed keypoints from its fitted outline, as `detect` does.",
    ),
) -> None:
    """Keypoint accuracy over visible keypoints, per category and overall, at 224 x 224.

    [bold]Examples[/]

      clasp eval keypoints --data data/kp --split test

      clasp eval keypoints --data data/kp --checkpoint runs/kp/model.pt --json-out eval.json

      clasp eval keypoints --coco my_frames/labels.json        # your own labelled depth frames
    """
    if (data is None) == (coco is None):
        raise fail("give --data DIR (a generated dataset) or --coco FILE (your labelled frames)", code=2)
    import torch
    from rich.table import Table

    from clasp_cli.io_utils import write_text_atomic
    from clasp_cli.perception.checkpoint import CheckpointError
    from clasp_cli.perception.dataset.loader import load_split
    from clasp_cli.perception.dataset.shards import DatasetError
    from clasp_cli.perception.detector import Detector
    from clasp_cli.perception.train.loop import evaluate_store

    torch.set_num_threads(threads)
    import cv2

    cv2.setNumThreads(threads)  # the RANSAC/inpainting pre-processing, likewise
    try:
        detector = Detector.load(checkpoint, pose_search=pose_search, silhouette_names=silhouette_names)
    except CheckpointError as exc:
        raise fail(str(exc)) from exc
    if coco is not None:
        from clasp_cli.commands._common import require_file
        from clasp_cli.commands.detect import read_depth
        from clasp_cli.perception.coco import CocoError, evaluate_coco

        require_file(coco)
        try:
            rows, count = evaluate_coco(detector, coco, images, lambda p: read_depth(p, depth_scale))
        except (CocoError, ValueError, OSError) as exc:
            raise fail(str(exc), "see docs/perception.md, 'Your own frames (COCO)'") from None
        source, frames_per = str(coco), 1
    else:
        try:
            store = load_split(data, split, limit=limit)
        except DatasetError as exc:
            raise fail(str(exc)) from exc
        frames = int(detector.meta.get("train_config", {}).get("frames", 1))
        rows = evaluate_store(
            detector.model,
            store,
            frames=frames,
            detector=detector if pose_search or silhouette_names else None,
        ).summary()
        source, count, frames_per = f"{data} [{split}]", len(store), store.frames
    table = Table(title=f"keypoints on {source}: {count} sequences x {frames_per} frames")
    columns = (
        "category",
        "AKD px",
        "median px",
        "AP@8 %",
        "AP@4 %",
        "AP@2 %",
        "keypoints",
        "any-name",
    )
    for column in columns:
        table.add_column(column, justify="left" if column == "category" else "right")
    for name, row in rows.items():
        table.add_row(
            name,
            f"{row['akd']:.2f}",
            f"{row['median']:.2f}",
            f"{row['ap8']:.1f}",
            f"{row['ap4']:.1f}",
            f"{row['ap2']:.1f}",
            str(row["count"]),
            f"{row['akd_any_name']:.2f}",
        )
    report = {
        "checkpoint": str(detector.path),
        "data": str(data) if data is not None else None,
        "coco": str(coco) if coco is not None else None,
        "split": split if data is not None else None,
        "sequences": count,
        "frames": frames_per,
        "metrics": rows,
    }
    if json_path is not None:
        write_text_atomic(json_path, json.dumps(report, indent=2) + "\n")
    if as_json:
        print_json(report)
        return
    console.print(table)
    console.print(
        "any-name: AKD of each prediction against the nearest visible keypoint of any name "
        "(small here, large AKD: the places are found, the names are not)"
    )


def register(app: typer.Typer) -> None:
    app.add_typer(eval_app, name="eval")
