"""Does the detector know when it is wrong? Its per-keypoint peak score, visibility probability and the
pose search's layout residual, against the keypoint's actual error, on a dataset split (issue 14).

    python benchmarks/detector_confidence.py --data /work/runs/kp-v6 --split val \
        --json docs/perception-runs/confidence.kp-v6.val.json

For every visible ground-truth keypoint of every frame (224 x 224 pixels, as `clasp eval keypoints`):
the error, the network's heatmap peak and visibility probability at the found place, and the frame's
Procrustes residual of the chosen pose (the same for all its keypoints). Reported: how well each signal
ranks right (error <= 8 px) above wrong keypoints (AUROC), and what keeping only keypoints above a
threshold leaves (share kept, AP@8 and AKD of the kept); and how well the scores are calibrated
(expected calibration error, Brier score) for the raw peak and for the calibrated score.

    # fit the calibration that ships beside the checkpoint (on validation frames), then judge it on test:
    python benchmarks/detector_confidence.py --data /work/runs/kp-v6 --split val \
        --fit clasp_cli/perception/checkpoints/keypoints-default.calibration.json
    python benchmarks/detector_confidence.py --data /work/runs/kp-v6 --split test
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np


def auroc(score: np.ndarray, right: np.ndarray) -> float:
    """P(score of a right keypoint > score of a wrong one), ties half (Mann-Whitney); NaN scores (no
    residual: garments named from the image alone) are left out."""
    finite = np.isfinite(score)
    score, right = score[finite], right[finite]
    pos, neg = score[right], score[~right]
    if len(pos) == 0 or len(neg) == 0:
        return float("nan")
    order = np.argsort(np.concatenate([pos, neg]), kind="mergesort")
    ranks = np.empty(len(order))
    ranks[order] = np.arange(1, len(order) + 1)
    values = np.concatenate([pos, neg])
    for v in np.unique(values):  # average ranks of ties
        tie = values == v
        ranks[tie] = ranks[tie].mean()
    return float((ranks[: len(pos)].sum() - len(pos) * (len(pos) + 1) / 2) / (len(pos) * len(neg)))


def collect(detector, store, frames: int, batch: int = 16) -> dict[str, np.ndarray]:
    from clasp_cli.garments.ontology import CATEGORIES
    from clasp_cli.perception.channels import channel_layout
    from clasp_cli.perception.train.batches import keypoint_batch

    layout = channel_layout()
    model = detector.model
    pairs = [(s, t) for s in range(len(store)) for t in range(store.frames)]
    rows: dict[str, list] = {k: [] for k in ("error", "peak", "prob", "residual", "category", "frame")}
    for start in range(0, len(pairs), batch):
        chunk = np.array(pairs[start : start + batch])
        data = keypoint_batch(
            store, chunk[:, 0], chunk[:, 1], model.config.stride, model.config.heatmap_size, 1.0, 0.0, frames
        )
        for row, (s, t) in enumerate(chunk):
            category = CATEGORIES[int(store.category[s])]
            sl = layout[category]
            if sl.stop > model.config.num_keypoints:
                continue
            found = detector.clip_detection(data["input"][row].numpy(), category)
            visible = store.visible[s, t, sl]
            error = np.linalg.norm(found.uv[sl] - store.uv[s, t, sl], axis=-1)[visible]
            rows["error"].append(error)
            rows["peak"].append(found.peak[sl][visible])
            rows["prob"].append(found.prob[sl][visible])
            rows["residual"].append(np.full(len(error), found.residual))
            rows["category"].append(np.full(len(error), category))
            rows["frame"].append(np.full(len(error), start + row))
    return {k: np.concatenate(v) for k, v in rows.items()}


def keep_table(signal: np.ndarray, error: np.ndarray, thresholds) -> list[dict]:
    out = []
    for th in thresholds:
        kept = ~(signal < th)  # NaN (no residual) is kept
        e = error[kept]
        out.append(
            {
                "threshold": float(th),
                "kept_pct": round(100 * kept.mean(), 1),
                "ap8_kept": round(100 * float((e <= 8).mean()), 1) if e.size else None,
                "akd_kept": round(float(e.mean()), 2) if e.size else None,
                "ap8_dropped": round(100 * float((error[~kept] <= 8).mean()), 1) if (~kept).any() else None,
            }
        )
    return out


def reliability(score: np.ndarray, right: np.ndarray, bins: int = 10) -> list[dict]:
    """Per score bin: keypoints, mean score and share right (a calibrated score has the two equal)."""
    index = np.minimum((score * bins).astype(int), bins - 1)
    return [
        {
            "bin": f"{b / bins:.1f}-{(b + 1) / bins:.1f}",
            "keypoints": int((index == b).sum()),
            "mean_score": round(float(score[index == b].mean()), 3),
            "right_pct": round(100 * float(right[index == b].mean()), 1),
        }
        for b in range(bins)
        if (index == b).any()
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, required=True)
    parser.add_argument("--split", default="val")
    parser.add_argument("--checkpoint", type=Path, default=None)
    parser.add_argument("--limit", type=int, default=None, help="only the first N sequences")
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--json", type=Path, default=None)
    parser.add_argument("--rows", type=Path, default=None, help="also save the per-keypoint rows (.npz)")
    parser.add_argument("--fit", type=Path, default=None, help="fit a score calibration here on this split")
    parser.add_argument("--radius", type=float, default=8.0, help="pixels within which a keypoint is right")
    args = parser.parse_args()

    import torch

    from clasp_cli.perception.dataset.loader import load_split
    from clasp_cli.perception.detector import Detector

    torch.set_num_threads(args.threads)
    detector = Detector.load(args.checkpoint)
    store = load_split(args.data, args.split, limit=args.limit)
    frames = int(detector.meta.get("train_config", {}).get("frames", 1))
    d = collect(detector, store, frames)
    right = d["error"] <= args.radius
    calibration = detector.calibration
    if args.fit is not None:
        from clasp_cli.perception.calibration import fit
        from clasp_cli.provenance import provenance

        commit = str(provenance()["commit"])[:7]
        where = f"{detector.path.name} on {args.data.name} [{args.split}], commit {commit}"
        calibration = fit(d["peak"], d["prob"], d["residual"], right, args.radius, where)
        calibration.write(args.fit)
    # the residual is a badness: negate it so that higher means more trustworthy, as for the others
    signals = {"peak": d["peak"], "prob": d["prob"], "neg_residual": -d["residual"]}
    items = list(signals.items())
    residual_thresholds = (-1e9, -0.5, -0.35, -0.25, -0.2, -0.15, -0.1)
    from clasp_cli.perception.calibration import expected_calibration_error

    scores = {"peak": d["peak"]}
    if calibration is not None:
        scores["calibrated"] = calibration.probability(d["peak"], d["prob"], d["residual"])
        signals["calibrated"] = scores["calibrated"]
        items = list(signals.items())
    report = {
        "checkpoint": str(detector.path),
        "calibration": calibration.model_dump() if calibration is not None else None,
        "radius_px": args.radius,
        "scores": {
            name: {
                "ece": round(expected_calibration_error(score, right), 3),
                "brier": round(float(np.mean((score - right) ** 2)), 3),
                "reliability": reliability(score, right),
            }
            for name, score in scores.items()
        },
        "data": f"{args.data} [{args.split}]",
        "keypoints": int(len(right)),
        "frames": int(len(np.unique(d["frame"]))),
        "ap8": round(100 * float(right.mean()), 1),
        "akd": round(float(d["error"].mean()), 2),
        "auroc": {name: round(auroc(s, right), 3) for name, s in signals.items()},
        "auroc_by_category": {
            c: {name: round(auroc(s[d["category"] == c], right[d["category"] == c]), 3) for name, s in items}
            for c in sorted(set(d["category"]))
        },
        "keep_by_peak": keep_table(d["peak"], d["error"], (0.0, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7)),
        "keep_by_residual": keep_table(-d["residual"], d["error"], residual_thresholds),
    }
    text = json.dumps(report, indent=1)
    print(text)
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(text + "\n")
    if args.rows is not None:
        np.savez_compressed(args.rows, **d)


if __name__ == "__main__":
    main()
