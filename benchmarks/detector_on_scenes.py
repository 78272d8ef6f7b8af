"""The keypoint detector on the simulator's own task scenes, against the oracle (not a test).

    python benchmarks/detector_on_scenes.py [--checkpoint PATH] [--states flat,rotated,crumpled]
        [--variants 5] [--seed 0] [--categories towel,tshirt] [--json out.json]

`clasp eval keypoints` measures the detector on the dataset's test split (geometric deformations under
any yaw). What `clasp run` sees is different: the physics-simulated initial states of the task files
(`flat`: the canonical pose, used by the folding, hanging and placing tasks; `rotated`; `crumpled`:
picked, dropped and settled by the physics, used by the flattening tasks). This script builds those
scenes for each category's unseen test garments, detects keypoints on the rendered depth, and compares
them with the oracle (`clasp run --keypoints oracle`) over the keypoints the oracle sees: AKD and AP
in pixels at 224 x 224, as in Table I. Each scene is detected three times on the same rendered frame: as
`detect` runs (the pose search and the silhouette's names), without the silhouette's names (rows marked
"no silhouette"), and without either (rows marked "no search").
"""

from __future__ import annotations

import argparse
import json

import numpy as np


def measure(
    checkpoint: str | None, states: list[str], variants: int, seed: int, categories: list[str] | None = None
) -> dict:
    from rich.progress import Progress

    from clasp_cli.garments.mesh import make_garment
    from clasp_cli.garments.mesh import variants as garment_variants
    from clasp_cli.garments.ontology import CATEGORIES
    from clasp_cli.observation import ModelObserver, OracleObserver
    from clasp_cli.perception.metrics import summarise
    from clasp_cli.sim import ClothScene

    model, oracle = ModelObserver(checkpoint), OracleObserver()
    plain, searched = ModelObserver(checkpoint), ModelObserver(checkpoint)
    plain.detector.pose_search = plain.detector.silhouette_names = False
    searched.detector.silhouette_names = False
    modes = ("", " no silhouette", " no search")
    errors: dict[tuple[str, str], list[float]] = {}
    jobs = [
        (c, s, v)
        for s in states
        for c in (categories or CATEGORIES)
        for v in garment_variants(c, "test")[:variants]
    ]
    with Progress() as progress:
        bar = progress.add_task("scenes", total=len(jobs))
        for category, state, variant in jobs:
            with ClothScene(None, make_garment(category, variant), state, seed=seed + variant) as scene:
                truth = oracle.observe(scene).keypoints
                found = {
                    mode: observer.observe(scene).keypoints
                    for mode, observer in zip(modes, (model, searched, plain), strict=True)
                }
            for mode, keypoints in found.items():
                for name, kp in truth.keypoints.items():
                    if kp.visible and name in keypoints.keypoints:
                        guess = keypoints.keypoints[name]
                        errors.setdefault((category, state + mode), []).append(
                            float(np.hypot(guess.u - kp.u, guess.v - kp.v))
                        )
            progress.advance(bar)
    rows = {f"{c}/{s}": summarise(np.array(e)) for (c, s), e in sorted(errors.items())}
    for state in [s + mode for s in states for mode in modes]:
        rows[f"overall/{state}"] = summarise(
            np.concatenate([np.array(e) for (c, s), e in errors.items() if s == state])
        )
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--checkpoint", default=None, help="keypoints.pt (default: the shipped one)")
    parser.add_argument("--states", default="flat,rotated,crumpled")
    parser.add_argument("--variants", type=int, default=5, help="test garments per category (up to 10)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--categories", default=None, help="comma-separated (default: every category)")
    parser.add_argument("--json", default=None, help="also write the rows as JSON here")
    args = parser.parse_args()

    import torch
    from rich.console import Console
    from rich.table import Table

    torch.set_num_threads(1)
    categories = args.categories.split(",") if args.categories else None
    rows = measure(args.checkpoint, args.states.split(","), args.variants, args.seed, categories)
    table = Table(title="detector vs oracle on simulated task scenes (test garments)")
    for column in ("category/state", "AKD px", "median px", "AP@8", "AP@4", "AP@2", "keypoints"):
        table.add_column(column, justify="left" if column == "category/state" else "right")
    for key, r in rows.items():
        table.add_row(key, *(f"{r[k]:.1f}" for k in ("akd", "median", "ap8", "ap4", "ap2")), str(r["count"]))
    Console().print(table)
    if args.json:
        with open(args.json, "w") as handle:
            json.dump({"checkpoint": args.checkpoint or "shipped", "rows": rows}, handle, indent=2)


if __name__ == "__main__":
    main()
