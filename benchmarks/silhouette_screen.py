"""How well the closed loop's flat-size estimate reads detected looks: every look of flattening episodes
with the detector, saved, then the estimator replayed over them, look by look, as the loop would.

    python benchmarks/silhouette_screen.py collect LOOKS.npz --seed 3 --trials 5 [--tasks 'flatten-*']
    python benchmarks/silhouette_screen.py replay LOOKS.npz [MORE.npz ...] [--iou 0.9] [--gate 0.88 0.9]

`collect` runs the episodes (the detector's keypoints, the shipped loop) and keeps, for each look, the
depth mask, the camera's scale, the detected keypoints with their scores and world points, and the
simulator's true coverage (analysis only: the loop never reads it); it rewrites LOOKS.npz atomically
after every trial. `replay` feeds each episode's looks in order to two estimators and compares the
estimated coverage with the true one:

- `layout`: the affine fit of the category's keypoint layout, as for exact keypoints;
- `silhouette`: what the loop does with detected keypoints (clasp_cli/loop/flat_estimate.py), at each
  `--iou` threshold (a look sizes the garment) and `--gate` threshold (a look may end the flattening:
  of the looks that read flat, how many `looks_flat` held back, at a flat garment and at one not flat).

A look "reads flat" when its estimated coverage reaches the flattening target (0.93, the family's loop
policy) and "is flat" when its true coverage reaches the success threshold (0.9). The looks were made by
the loop as it was, so this measures the estimate on those looks, not what the loop would then have done.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path
from types import SimpleNamespace

import numpy as np

READS_FLAT = 0.93  # the flattening family's target_coverage
IS_FLAT = 0.9  # the flattening tasks' success threshold


def _save(path: Path, looks: list[dict], masks: list[np.ndarray]) -> None:
    packed = [np.packbits(m.ravel()) for m in masks]
    offsets = np.cumsum([0] + [len(p) for p in packed])
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".npz")
    os.close(fd)
    with open(tmp, "wb") as handle:
        np.savez_compressed(
            handle,
            looks=np.array(json.dumps(looks)),
            masks=np.concatenate(packed) if packed else np.zeros(0, np.uint8),
            offsets=offsets,
        )
    os.chmod(tmp, 0o644)  # mkstemp makes it private; a record is for sharing
    os.replace(tmp, path)


def load_looks(path: Path) -> list[tuple[dict, np.ndarray]]:
    data = np.load(path, allow_pickle=False)
    looks, packed, offsets = json.loads(str(data["looks"])), data["masks"], data["offsets"]
    out = []
    for i, look in enumerate(looks):
        h, w = look["shape"]
        bits = np.unpackbits(packed[offsets[i] : offsets[i + 1]])[: h * w]
        out.append((look, bits.reshape(h, w).astype(bool)))
    return out


def collect(args: argparse.Namespace) -> None:
    import clasp_cli.observation as observation_module
    from clasp_cli.bench.runner import TrialConfig, run_trial
    from clasp_cli.bench.trials import make_trials
    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.loop.episode_loop import _true_coverage

    looks: list[dict] = []
    masks: list[np.ndarray] = []
    current: dict = {}
    observe = observation_module.ModelObserver.observe

    def recording_observe(self, scene):
        seen = observe(self, scene)
        kps = seen.keypoints.keypoints
        looks.append(
            {
                **current,
                "garment": scene.garment.category,
                "shape": list(seen.mask.shape),
                "camera": {
                    "height": float(seen.camera.camera_height),
                    "fx": float(seen.camera.fx),
                    "fy": float(seen.camera.fy),
                },  # fmt: skip
                "keypoints": {n: [kp.u, kp.v, kp.visible, kp.score] for n, kp in kps.items()},
                "points": {n: [float(c) for c in np.asarray(p, float)[:2]] for n, p in seen.points.items()},
                "true_coverage": _true_coverage(scene),
            }
        )
        masks.append(np.asarray(seen.mask, bool))
        return seen

    observation_module.ModelObserver.observe = recording_observe
    trials = make_trials(default_tasks().select(args.tasks), args.trials, args.seed)
    config = TrialConfig(keypoints="model", backend=args.backend)
    for trial in trials:
        current.update(task=trial.task, trial=trial.trial, seed=args.seed)
        record = run_trial(trial, config)
        print(
            f"{trial.task} #{trial.trial}: {'ok' if record['success'] else record['reason']}", file=sys.stderr
        )
        _save(args.output, looks, masks)


def _observation(look: dict, mask: np.ndarray):
    from clasp_cli.dsl.keypoints import Keypoint, KeypointSet
    from clasp_cli.observation import Observation

    camera = SimpleNamespace(
        camera_height=look["camera"]["height"], fx=look["camera"]["fx"], fy=look["camera"]["fy"]
    )
    keypoints = KeypointSet(
        garment=look["garment"],
        image_size=(mask.shape[1], mask.shape[0]),
        keypoints={
            n: Keypoint(u=u, v=v, visible=vis, score=s) for n, (u, v, vis, s) in look["keypoints"].items()
        },
    )
    points = {n: np.array([*xy, 0.0]) for n, xy in look["points"].items()}
    return Observation(np.zeros((1, 1)), keypoints, points, camera, _mask=mask)


def _score(name: str, episodes: dict, update) -> dict:
    from clasp_cli.loop.flat_estimate import FlatEstimate

    errors, flat_missed, flat, false_flat, not_flat = [], 0, 0, 0, 0
    held_at_flat, held_not_flat = 0, 0  # looks reading flat that `looks_flat` kept from ending the loop
    for seq in episodes.values():
        estimate = FlatEstimate(seq[0][0])
        for _, true, observation in seq:
            update(estimate, observation)
            estimated = estimate.coverage(observation)
            errors.append(estimated - true)
            held = estimated >= READS_FLAT and estimate.looks_flat is False
            if true >= IS_FLAT:
                flat += 1
                flat_missed += estimated < READS_FLAT
                held_at_flat += held
            else:
                not_flat += 1
                false_flat += estimated >= READS_FLAT
                held_not_flat += held
    e = np.array(errors)
    return {
        "estimator": name,
        "mean_abs_error": round(float(np.abs(e).mean()), 3),
        "mean_error": round(float(e.mean()), 3),
        "within_0.1": round(float(np.mean(np.abs(e) < 0.1)), 2),
        "flat_read_not_flat": f"{flat_missed}/{flat}",
        "not_flat_read_flat": f"{false_flat}/{not_flat}",
        "of_those_held_back_by_looks_flat": {"flat": held_at_flat, "not_flat": held_not_flat},
    }


def replay(args: argparse.Namespace) -> None:
    import clasp_cli.loop.flat_estimate as flat_estimate

    episodes: dict = {}
    for path in args.looks:
        for look, mask in load_looks(path):
            key = (look.get("seed"), look["task"], look["trial"])
            episodes.setdefault(key, []).append(
                (look["garment"], look["true_coverage"], _observation(look, mask))
            )
    rows = [_score("layout", episodes, lambda e, o: e._update_from_keypoints(o))]
    shipped = flat_estimate.SILHOUETTE_IOU, flat_estimate.LOOKS_FLAT_IOU
    try:
        for iou in args.iou or [shipped[0]]:
            for gate in args.gate or [shipped[1]]:
                flat_estimate.SILHOUETTE_IOU, flat_estimate.LOOKS_FLAT_IOU = iou, gate
                name = f"silhouette (IoU {iou}, looks flat from {gate})"
                rows.append(_score(name, episodes, lambda e, o: e.update(o)))
    finally:
        flat_estimate.SILHOUETTE_IOU, flat_estimate.LOOKS_FLAT_IOU = shipped
    looks = sum(len(s) for s in episodes.values())
    print(json.dumps({"episodes": len(episodes), "looks": looks, "estimators": rows}, indent=2))


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", required=True)
    c = sub.add_parser("collect", help="run flattening episodes with the detector, saving every look")
    c.add_argument("output", type=Path)
    c.add_argument("--seed", type=int, default=3)
    c.add_argument("--trials", type=int, default=5)
    c.add_argument("--tasks", default="flatten-*")
    c.add_argument("--backend", default="pybullet")
    r = sub.add_parser("replay", help="replay the flat-size estimators over saved looks")
    r.add_argument("looks", type=Path, nargs="+")
    r.add_argument("--iou", type=float, nargs="*", help="sizing IoU thresholds (default: the shipped one)")
    r.add_argument("--gate", type=float, nargs="*", help="looks-flat IoU thresholds (default: shipped)")
    args = parser.parse_args()
    collect(args) if args.command == "collect" else replay(args)


if __name__ == "__main__":
    main()
