"""An episode's files: plan, keypoints, result record, before/after pictures, GIF, trajectory export."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from clasp_cli.episode import EpisodeResult
from clasp_cli.io_utils import write_bytes_atomic, write_text_atomic
from clasp_cli.pictures import png_bytes


def write_gif(
    frames: list[np.ndarray],
    path: Path,
    fps: int = 10,
    max_frames: int = 80,
    captions: list[str] | None = None,
    arms: list[dict] | None = None,
) -> None:
    """Animated GIF of depth frames on one colour scale for the whole episode (the same height is the
    same colour in every frame), each captioned with the step it was taken during (Pillow ships with
    matplotlib). At most `max_frames` frames, evenly spaced, at the camera's resolution. `arms`: per
    frame, the robot's arms to draw over it (robot/arm_frames.py ArmFrames.pixels)."""
    import io

    from PIL import Image

    from clasp_cli.pictures import DepthScale, depth_picture

    keep = np.unique(np.linspace(0, len(frames) - 1, min(len(frames), max_frames)).round().astype(int))
    scale = DepthScale.of(*[frames[i] for i in keep])
    texts = captions if captions is not None and len(captions) == len(frames) else [""] * len(frames)
    overlays = arms if arms is not None and len(arms) == len(frames) else [None] * len(frames)
    images = [Image.fromarray(depth_picture(frames[i], None, scale, upscale=1, text=texts[i], lines=2,
                                            arms=overlays[i]))
              for i in keep]  # fmt: skip
    buffer = io.BytesIO()
    images[0].save(
        buffer, format="GIF", save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0
    )
    write_bytes_atomic(path, buffer.getvalue())


def episode_pictures(result: EpisodeResult) -> dict[str, np.ndarray]:
    """before.png and after.png: one colour scale for both, the keypoints, and what happened."""
    from clasp_cli.pictures import DepthScale, depth_picture

    depths = [d for d in (result.depth_before, result.depth_after) if d is not None]
    if not depths:
        return {}
    scale = DepthScale.of(*depths)
    metric = ", ".join(f"{k} {v:.3g}" for k, v in (result.metric or {}).items() if isinstance(v, int | float))
    where = f"{result.task} ({result.garment} #{result.variant}, seed {result.seed})"
    out = {}
    if result.depth_before is not None:
        out["before"] = depth_picture(result.depth_before, result.keypoints, scale, text=f"before: {where}")
    if result.depth_after is not None:
        verdict = "success" if result.success else "failed"
        text = f"after: {verdict}: {result.reason}" + (f" ({metric})" if metric else "")
        out["after"] = depth_picture(result.depth_after, result.keypoints_after, scale, text=text,
                                     ok=bool(result.success))  # fmt: skip
    return out


EPISODE_FILES = (
    "plan.clasp",
    "keypoints.json",
    "before.png",
    "after.png",
    "episode.gif",
    "joints.json",
    "result.json",
)


def write_episode(
    result: EpisodeResult, outdir: Path, export: Path | None = None, arms=None
) -> dict[str, Path]:
    """Write the episode's files into `outdir`, so that it ends up holding this episode's files only
    (`arms`, robot/arm_frames.py ArmFrames: drawn in the GIF, and their joint trajectory, joints.json).

    They are written into a staging folder inside `outdir` first; then the files a previous episode left
    there and this one does not write are removed, and the new ones moved in, result.json last (a
    reader that sees it sees a whole episode). A failure while writing leaves the old files as they were.
    """
    import os
    import shutil
    import tempfile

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
        for name, picture in episode_pictures(result).items():
            staged[name] = stage / f"{name}.png"
            write_bytes_atomic(staged[name], png_bytes(picture))
        if len(result.frames) > 1:
            staged["gif"] = stage / "episode.gif"
            overlay = arms.pixels(result.camera) if arms is not None and result.camera is not None else None
            write_gif(result.frames, staged["gif"], captions=result.frame_captions, arms=overlay)
        if arms is not None:
            staged["joints"] = stage / "joints.json"
            write_text_atomic(staged["joints"], arms.joint_document().model_dump_json(indent=1))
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
