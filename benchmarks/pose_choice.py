"""How the pose search picks its turn, against other rules and a perfect choice (not a test).

    python benchmarks/pose_choice.py --data DIR [--split val] [--limit 96] [--json out.json]

The pose search (perception/pose_search.py) runs the network on the frame as it lies and on four quarter
turns of its principal-axis alignment, and keeps the candidate whose keypoints the canonical layout fits
best (the layout residual). On a dataset's deformed frames that choice is where much of the error is
made, so this script scores each rule of choosing on the same candidates, per sequence program of the
dataset generator (fold, drag, physics rollout, ...):

- `residual`: the shipped rule;
- `trimmed K`: the residual refitted on the fraction K of keypoints the fit explains best (a fold moves
  some keypoints and leaves the others in the layout);
- `head`: the input turned upright by the network's own orientation read-out (the auxiliary head trained
  with `--orientation-weight`), as a sixth candidate taken alone;
- `most upright`: of the five, the candidate whose turned input the head reads as nearest upright;
- `best of 5`: whichever candidate is nearest the labels (a perfect choice: what no rule can beat).

Errors are over the keypoints visible in the labels, pixels at 224 x 224, as `clasp eval keypoints`. The
towel is left out: its names follow the image and it is not searched.
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict
from pathlib import Path

import numpy as np

TRIMS = (0.8, 0.7, 0.6)


def similarity_fit(reference: np.ndarray, observed: np.ndarray, weight: np.ndarray) -> np.ndarray:
    """`reference` (K, 2) carried onto `observed` by the weighted least-squares similarity transform."""
    w = weight[:, None] / weight.sum()
    a = reference - (reference * w).sum(0)
    centre = (observed * w).sum(0)
    b = observed - centre
    norm = float((w * a * a).sum())
    dot = float((w * a * b).sum())
    cross = float((w[:, 0] * (a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0])).sum())
    scale, theta = np.hypot(dot, cross) / max(norm, 1e-12), np.arctan2(cross, dot)
    rotation = np.array([[np.cos(theta), -np.sin(theta)], [np.sin(theta), np.cos(theta)]])
    return scale * a @ rotation.T + centre


def trimmed_residual(reference: np.ndarray, observed: np.ndarray, keep: float, rounds: int = 3) -> float:
    """The layout residual over the `keep` share of keypoints the fit explains best, refitted on them."""
    weight = np.ones(len(reference))
    count = max(3, round(keep * len(reference)))
    for _ in range(rounds):
        misfit = np.linalg.norm(observed - similarity_fit(reference, observed, weight), axis=1)
        weight = np.zeros(len(reference))
        weight[np.argsort(misfit)[:count]] = 1.0
    misfit = np.linalg.norm(observed - similarity_fit(reference, observed, weight), axis=1)
    spread = np.sqrt(((observed - observed.mean(0)) ** 2).sum(1).mean())
    return float(np.sqrt((misfit[weight > 0] ** 2).mean()) / max(spread, 1e-12))


def sequence_programs(root: Path, split: str) -> list[str]:
    """The generator's program of every sequence of the split, in `load_split`'s order."""
    manifest = json.loads((root / "manifest.json").read_text())
    programs: list[str] = []
    for shard in manifest["shards"]:
        if shard["split"] == split:
            with np.load(root / shard["file"], allow_pickle=False) as data:
                programs += [str(p) for p in data["program"]]
    return programs


def measure(data: Path, split: str, limit: int | None, checkpoint: str | None) -> dict:
    import cv2
    import torch
    from rich.progress import Progress

    from clasp_cli.garments.ontology import CATEGORIES
    from clasp_cli.perception.channels import channel_layout
    from clasp_cli.perception.dataset.loader import load_split
    from clasp_cli.perception.detector import Detector
    from clasp_cli.perception.heatmaps import decode_heatmaps, heatmap_to_image
    from clasp_cli.perception.orientation import canonical_layout
    from clasp_cli.perception.pose_search import (
        IMAGE_NAMED,
        apply_affine,
        layout_residual,
        principal_angle_deg,
        turn_clip,
        turn_matrices,
    )
    from clasp_cli.perception.train.loop import keypoint_batch

    torch.set_num_threads(1)
    model = Detector.load(checkpoint).model.eval()
    if not model.config.orientation_head:
        raise SystemExit("this checkpoint has no orientation head: the `head` rules need one")
    store = load_split(data, split, limit=limit)
    programs = sequence_programs(data, split)
    slices, layout = channel_layout(), canonical_layout()
    size = int(store.inputs.shape[-1])
    centre = ((size - 1) / 2.0, (size - 1) / 2.0)
    identity = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])

    def network(batch: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        with torch.inference_mode():
            heat, _, orientation = model.forward_all(torch.from_numpy(batch))
        xy, _ = decode_heatmaps(heat.float())
        angles = np.degrees(np.arctan2(orientation[:, 1].float().numpy(), orientation[:, 0].float().numpy()))
        return heatmap_to_image(xy, model.config.stride).numpy(), angles

    rules = ["residual", *(f"trimmed {k}" for k in TRIMS), "head", "most upright", "best of 5"]
    errors: dict[str, dict[str, list[float]]] = {rule: defaultdict(list) for rule in rules}
    jobs = [
        (s, t)
        for s in range(len(store))
        if CATEGORIES[int(store.category[s])] not in IMAGE_NAMED
        for t in range(store.frames)
    ]
    with Progress() as progress:
        bar = progress.add_task("frames", total=len(jobs))
        for s, t in jobs:
            category = CATEGORIES[int(store.category[s])]
            sl, reference = slices[category], layout[slices[category]]
            batch = keypoint_batch(
                store,
                np.array([s]),
                np.array([t]),
                model.config.stride,
                model.config.heatmap_size,
                1.0,
                0.0,
                1,
            )
            clip = batch["input"][0].numpy()
            _, (lying_angle,) = network(clip[None])
            upright = cv2.getRotationMatrix2D(centre, float(lying_angle), 1.0)
            turns = [
                (identity, identity),
                *turn_matrices(principal_angle_deg(clip[-1] > 0), size),
                (upright, cv2.invertAffineTransform(upright)),
            ]
            uv, angles = network(np.stack([turn_clip(clip, forward) for forward, _ in turns]))
            found = [apply_affine(uv[k], inverse)[sl] for k, (_, inverse) in enumerate(turns)]
            true, visible = store.uv[s, t, sl], store.visible[s, t, sl]
            miss = [np.linalg.norm(f - true, axis=-1)[visible] for f in found]
            five = range(5)
            picks = {
                "residual": min(five, key=lambda k: layout_residual(reference, found[k])),
                **{
                    f"trimmed {keep}": min(
                        five, key=lambda k, keep=keep: trimmed_residual(reference, found[k], keep)
                    )
                    for keep in TRIMS
                },
                "head": 5,
                "most upright": min(five, key=lambda k: abs(angles[k])),
                "best of 5": min(five, key=lambda k: float(miss[k].mean()) if miss[k].size else 0.0),
            }
            for rule, k in picks.items():
                errors[rule][programs[s]] += miss[k].tolist()
                errors[rule]["all"] += miss[k].tolist()
            progress.advance(bar)
    return {
        rule: {
            program: {
                "akd": float(np.mean(e)),
                "ap8": float(100 * np.mean(np.asarray(e) <= 8)),
                "count": len(e),
            }
            for program, e in sorted(by_program.items())
        }
        for rule, by_program in errors.items()
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, required=True, help="a `clasp dataset generate` folder")
    parser.add_argument("--split", default="val")
    parser.add_argument("--limit", type=int, default=None, help="only the first N sequences")
    parser.add_argument("--checkpoint", default=None)
    parser.add_argument("--json", type=Path, default=None)
    args = parser.parse_args()
    result = measure(args.data, args.split, args.limit, args.checkpoint)
    programs = list(result["residual"])
    print("| rule | " + " | ".join(f"{p} AKD / AP@8" for p in programs) + " |")
    print("|---|" + "---|" * len(programs))
    for rule, row in result.items():
        print(
            f"| {rule} | " + " | ".join(f"{row[p]['akd']:.1f} / {row[p]['ap8']:.1f}" for p in programs) + " |"
        )
    if args.json:
        args.json.write_text(json.dumps(result, indent=1))


if __name__ == "__main__":
    main()
