"""An episode's files: plan, keypoints, result record, before/after pictures, GIF, trajectory export."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from clasp_cli.episode import EpisodeResult
from clasp_cli.io_utils import write_bytes_atomic, write_text_atomic


def _png_bytes(rgb: np.ndarray) -> bytes:
    import cv2

    ok, buf = cv2.imencode(".png", np.ascontiguousarray(rgb[:, :, ::-1]))
    if not ok:  # pragma: no cover - cv2 encodes any uint8 image
        raise RuntimeError("PNG encoding failed")
    return buf.tobytes()


def write_gif(frames: list[np.ndarray], path: Path, fps: int = 10, max_frames: int = 80) -> None:
    """Animated GIF of colour-mapped depth frames (Pillow ships with matplotlib).

    At most `max_frames` frames, evenly spaced, at the camera's resolution: encoding dominates the cost.
    """
    import io

    from PIL import Image

    from clasp_cli.sim.render import depth_to_png

    keep = np.unique(np.linspace(0, len(frames) - 1, min(len(frames), max_frames)).round().astype(int))
    images = [Image.fromarray(depth_to_png(frames[i], scale=1)) for i in keep]
    buffer = io.BytesIO()
    images[0].save(
        buffer, format="GIF", save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0
    )
    write_bytes_atomic(path, buffer.getvalue())


def write_episode(result: EpisodeResult, outdir: Path, export: Path | None = None) -> dict[str, Path]:
    from clasp_cli.sim.render import depth_to_png

    outdir.mkdir(parents=True, exist_ok=True)
    files: dict[str, Path] = {}
    if result.plan_text is not None:
        files["plan"] = outdir / "plan.clasp"
        write_text_atomic(files["plan"], result.plan_text)
    if result.keypoints is not None:
        files["keypoints"] = outdir / "keypoints.json"
        write_text_atomic(files["keypoints"], result.keypoints.to_json())
    for name, depth, kps in (
        ("before", result.depth_before, result.keypoints),
        ("after", result.depth_after, result.keypoints_after),
    ):
        if depth is not None:
            files[name] = outdir / f"{name}.png"
            write_bytes_atomic(files[name], _png_bytes(depth_to_png(depth, kps)))
    if len(result.frames) > 1:
        files["gif"] = outdir / "episode.gif"
        write_gif(result.frames, files["gif"])
    if export is not None and result.trajectory is not None:
        from clasp_cli.motion import export_trajectory

        export.parent.mkdir(parents=True, exist_ok=True)
        files["trajectory"] = export_trajectory(result.trajectory, export)
    files["result"] = outdir / "result.json"
    write_text_atomic(files["result"], json.dumps(result.record(), indent=2) + "\n")
    return files
