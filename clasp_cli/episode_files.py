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


EPISODE_FILES = ("plan.clasp", "keypoints.json", "before.png", "after.png", "episode.gif", "result.json")


def write_episode(result: EpisodeResult, outdir: Path, export: Path | None = None) -> dict[str, Path]:
    """Write the episode's files into `outdir`, so that it ends up holding this episode's files only.

    They are written into a staging folder inside `outdir` first; then the files a previous episode left
    there and this one does not write are removed, and the new ones moved in, result.json last (a
    reader that sees it sees a whole episode). A failure while writing leaves the old files as they were.
    """
    import os
    import shutil
    import tempfile

    from clasp_cli.sim.render import depth_to_png

    outdir.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(dir=outdir, prefix=".episode-"))
    staged: dict[str, Path] = {}
    try:
        if result.plan_text is not None:
            staged["plan"] = stage / "plan.clasp"
            write_text_atomic(staged["plan"], result.plan_text)
        if result.keypoints is not None:
            staged["keypoints"] = stage / "keypoints.json"
            write_text_atomic(staged["keypoints"], result.keypoints.to_json())
        for name, depth, kps in (
            ("before", result.depth_before, result.keypoints),
            ("after", result.depth_after, result.keypoints_after),
        ):
            if depth is not None:
                staged[name] = stage / f"{name}.png"
                write_bytes_atomic(staged[name], _png_bytes(depth_to_png(depth, kps)))
        if len(result.frames) > 1:
            staged["gif"] = stage / "episode.gif"
            write_gif(result.frames, staged["gif"])
        staged["result"] = stage / "result.json"
        write_text_atomic(staged["result"], json.dumps(result.record(), indent=2) + "\n")
        written = {path.name for path in staged.values()}
        for name in EPISODE_FILES:
            if name not in written:
                (outdir / name).unlink(missing_ok=True)  # an earlier episode's: not this one's
        files: dict[str, Path] = {}
        for key, path in sorted(staged.items(), key=lambda item: item[0] == "result"):
            files[key] = outdir / path.name
            os.replace(path, files[key])
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    if export is not None and result.trajectory is not None:
        from clasp_cli.motion import export_trajectory

        export.parent.mkdir(parents=True, exist_ok=True)
        files["trajectory"] = export_trajectory(result.trajectory, export)
    return files
