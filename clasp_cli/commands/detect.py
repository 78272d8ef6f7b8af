"""`clasp detect DEPTH`: semantic keypoints of a garment in a depth image."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import typer

from clasp_cli.commands._common import EXIT_USAGE, console, err_console, fail, require_file

if TYPE_CHECKING:  # numpy is imported inside the functions: `clasp --help` must start fast
    import numpy as np


def read_depth(path: Path, depth_scale: float) -> np.ndarray:
    """.npy in metres (float) or millimetres (integer, times depth_scale); a 16-bit PNG times
    depth_scale (metres per unit, 0.001 for millimetres). Raises ValueError with a clear message."""
    import numpy as np

    suffix = path.suffix.lower()
    if suffix == ".npy":
        try:
            depth = np.load(path, allow_pickle=False)
        except (ValueError, OSError) as exc:
            raise ValueError(f"{path}: not a readable .npy array ({exc})") from exc
        if np.issubdtype(depth.dtype, np.integer):
            return depth.astype(np.float64) * depth_scale
        if not np.issubdtype(depth.dtype, np.floating):
            raise ValueError(f"{path}: depth must be a float (metres) or integer array, got {depth.dtype}")
        return depth
    if suffix == ".png":
        import cv2

        image = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
        if image is None:
            raise ValueError(f"{path}: not a readable PNG image")
        if image.dtype != np.uint16 or image.ndim != 2:
            raise ValueError(
                f"{path}: a depth PNG is single-channel 16-bit (millimetres); this one is "
                f"{image.dtype} with shape {image.shape}"
            )
        return image.astype(np.float64) * depth_scale
    raise ValueError(f"{path}: expected a .npy (metres) or 16-bit .png (millimetres) depth image")


def register(app: typer.Typer) -> None:
    @app.command("detect")
    def detect(
        depth_path: Path = typer.Argument(..., metavar="DEPTH", help=".npy (metres) or 16-bit .png (mm)."),
        garment: str | None = typer.Option(
            None,
            "--garment",
            "-g",
            help="Garment category; omitted: the category whose keypoints the model finds most surely.",
        ),
        checkpoint: Path | None = typer.Option(None, help="Keypoint checkpoint (default: the shipped one)."),
        depth_scale: float = typer.Option(0.001, help="Metres per unit of integer depth (PNG, uint16 .npy)."),
        fx: float | None = typer.Option(
            None, help="Focal length in pixels: crops the image to the table area a training image covers."
        ),
        overlay: Path | None = typer.Option(None, "--output", "-o", help="Write an overlay PNG here."),
        json_out: bool = typer.Option(False, "--json", help="Print the keypoints JSON (KeypointSet)."),
        threads: int = typer.Option(1, help="torch threads."),
    ) -> None:
        """Detect semantic keypoints in a depth image (simulated or from a real RGB-D camera).

        [bold]Examples[/]

          clasp detect depth.npy --garment tshirt -o overlay.png

          clasp detect camera.png --depth-scale 0.001 --json
        """
        import numpy as np

        from clasp_cli.garments.ontology import canonical_garment, closest_garment
        from clasp_cli.perception.checkpoint import CheckpointError
        from clasp_cli.perception.detector import Detector
        from clasp_cli.perception.preprocess import DepthError

        require_file(depth_path)
        if garment is not None and canonical_garment(garment) is None:
            guess = closest_garment(garment)
            raise fail(
                f"unknown garment {garment!r}", f"did you mean {guess!r}?" if guess else None, code=EXIT_USAGE
            )
        if depth_scale <= 0:
            raise fail("--depth-scale must be positive", code=EXIT_USAGE)
        try:
            depth = read_depth(depth_path, depth_scale)
        except ValueError as exc:
            raise fail(str(exc)) from exc
        try:
            detector = Detector.load(checkpoint, threads=threads)
        except CheckpointError as exc:
            raise fail(str(exc)) from exc
        camera = type("Intrinsics", (), {"fx": fx})() if fx is not None else None
        try:
            result = detector.detect_full(depth, garment, camera)
        except (DepthError, ValueError) as exc:
            raise fail(f"{depth_path}: {exc}") from exc
        keypoints = result.keypoints
        if overlay is not None:
            from clasp_cli.perception.overlay import colourise, draw_keypoints, write_png

            image = colourise(np.where(depth > 0, depth, 0.0))
            scale = max(1, int(round(448 / max(depth.shape))))
            write_png(overlay, draw_keypoints(image, keypoints, scale=scale))
        if json_out:
            import sys

            sys.stdout.write(keypoints.to_json())
        else:
            from rich.table import Table

            table = Table(
                title=f"{keypoints.garment} keypoints in {depth_path.name} "
                f"({keypoints.image_size[0]}x{keypoints.image_size[1]} px)"
            )
            for column in ("descriptor", "u", "v", "visible", "score"):
                table.add_column(column, justify="left" if column == "descriptor" else "right")
            for name, kp in keypoints.keypoints.items():
                table.add_row(
                    name, f"{kp.u:.1f}", f"{kp.v:.1f}", "yes" if kp.visible else "no", f"{kp.score:.2f}"
                )
            console.print(table)
        if overlay is not None:
            err_console.print(f"overlay: {overlay}")
