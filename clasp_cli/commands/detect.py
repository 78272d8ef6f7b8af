"""`clasp detect DEPTH`: semantic keypoints of a garment in a depth image."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import typer

from clasp_cli.commands._choices import KeypointsFormat
from clasp_cli.commands._common import EXIT_USAGE, console, err_console, fail, require_file

if TYPE_CHECKING:  # numpy is imported inside the functions: `clasp --help` must start fast
    import numpy as np


MAX_DEPTH_PIXELS = 4096 * 4096  # a depth camera's frame is at most a few megapixels


def _depth_header(path: Path) -> tuple[tuple[int, ...], str]:
    """Shape and kind of a depth file from its header alone, before anything is decoded: a 200-byte .npy
    claiming 200000 x 200000 (or a 25000 x 25000 PNG) tried to allocate gigabytes."""
    import stat
    import struct

    import numpy as np

    if not stat.S_ISREG(path.stat().st_mode):
        raise ValueError(f"{path}: not a regular file")
    with open(path, "rb") as handle:
        if path.suffix.lower() == ".npy":
            try:
                version = np.lib.format.read_magic(handle)
                reader = (
                    np.lib.format.read_array_header_1_0
                    if version == (1, 0)
                    else np.lib.format.read_array_header_2_0
                )
                shape, _, dtype = reader(handle)
            except (ValueError, OSError, EOFError) as exc:
                raise ValueError(f"{path}: not a readable .npy array ({exc})") from None
            return tuple(int(n) for n in shape), dtype.kind
        head = handle.read(24)
        if len(head) < 24 or head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
            raise ValueError(f"{path}: not a readable PNG image")
        width, height = struct.unpack(">II", head[16:24])
        return (int(height), int(width)), "png"


def read_depth(path: Path, depth_scale: float) -> np.ndarray:
    """.npy in metres (float) or millimetres (integer, times depth_scale); a 16-bit PNG times
    depth_scale (metres per unit, 0.001 for millimetres). Raises ValueError with a clear message."""
    import numpy as np

    suffix = path.suffix.lower()
    if suffix not in (".npy", ".png"):
        raise ValueError(f"{path}: expected a .npy (metres) or 16-bit .png (millimetres) depth image")
    shape, _ = _depth_header(path)
    if len(shape) != 2 or min(shape, default=0) < 1:
        raise ValueError(f"{path}: a depth image is a 2-D array with pixels, this one has shape {shape}")
    if shape[0] * shape[1] > MAX_DEPTH_PIXELS:
        raise ValueError(
            f"{path}: {shape[1]} x {shape[0]} pixels is more than a depth frame ({MAX_DEPTH_PIXELS} at most)"
        )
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
        output_format: KeypointsFormat = typer.Option(
            "table",
            "--format",
            help="table, clasp (the KeypointSet JSON, as --json) or coco (a COCO keypoints file with "
            "one image and one scored annotation).",
        ),
        threads: int = typer.Option(1, help="torch threads."),
        pose_search: bool = typer.Option(
            True,
            "--pose-search/--no-pose-search",
            help="Try the garment's four axis-aligned turns and keep the one fitting its canonical layout "
            "(names right in any pose; about 4x the network time).",
        ),
        silhouette_names: bool = typer.Option(
            True,
            "--silhouette-names/--no-silhouette-names",
            help="On a garment lying flat, take keypoints the network misnamed or misplaced from the "
            "category's outline fitted to the depth mask (about 35 ms).",
        ),
    ) -> None:
        """Detect semantic keypoints in a depth image (simulated or from a real RGB-D camera).

        [bold]Examples[/]

          clasp detect depth.npy --garment tshirt -o overlay.png

          clasp detect camera.png --depth-scale 0.001 --json

          clasp detect frame.npy --garment towel --format coco > detections.json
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
            detector = Detector.load(
                checkpoint, threads=threads, pose_search=pose_search, silhouette_names=silhouette_names
            )
        except CheckpointError as exc:
            raise fail(str(exc)) from exc
        camera = type("Intrinsics", (), {"fx": fx})() if fx is not None else None
        try:
            result = detector.detect_full(depth, garment, camera)
        except (DepthError, ValueError) as exc:
            raise fail(f"{depth_path}: {exc}") from exc
        keypoints = result.keypoints
        if overlay is not None:
            from clasp_cli.perception.overlay import write_png
            from clasp_cli.pictures import depth_picture

            scale = max(1, int(round(448 / max(depth.shape))))
            title = f"{keypoints.garment} keypoints detected in {depth_path.name}"
            picture = depth_picture(np.where(depth > 0, depth, np.nan), keypoints, upscale=scale, text=title)
            write_png(overlay, picture)
        if output_format == "coco":
            from clasp_cli.commands._common import print_json
            from clasp_cli.perception.coco import to_coco

            print_json(to_coco([(depth_path.name, keypoints)], with_scores=True))
        elif json_out or output_format == "clasp":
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
            calibration = detector.calibration
            console.print(
                f"score: the probability that the keypoint lies within {calibration.radius_px:g} px (at "
                "224 x 224) of the truth (the checkpoint's calibration)"
                if calibration is not None
                else "score: the heatmap peak (no calibration beside the checkpoint: not a probability)",
                markup=False,
            )
        if overlay is not None:
            err_console.print(f"overlay: {overlay}")
