"""The two physics engines on the same bench trials in ONE run: episode wall time and successes, paired.

    python benchmarks/engine_pair.py [--tasks 'fold-*,flatten-*'] [--trials 2] [--workers 2]
                                     [--json out.json]

Each bench trial (the seeds and garment instances `clasp bench` draws) runs once on PyBullet and once on
MuJoCo, the two submitted back to back (the order alternating from one trial to the next) to one pool of
`--workers` processes, so a load that drifts during the run hits both engines alike. Oracle keypoints,
closed loop, each engine at its own defaults (time step, solver settings, per-family mesh spacing).
Prints, per task family and over all, the successes and the mean episode wall time on each engine and
their ratio (PyBullet over MuJoCo: how many times cheaper MuJoCo's episodes are).
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time
from collections import defaultdict

ENGINES = ("pybullet", "mujoco")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--tasks", default="*", help="comma-separated task-id globs (as clasp bench)")
    parser.add_argument("--trials", type=int, default=2, help="trials per task (the bench's first N)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", default=None, help="write every record and the summary here")
    args = parser.parse_args()

    from clasp_cli.bench.runner import TrialConfig, run_local
    from clasp_cli.bench.trials import make_trials
    from clasp_cli.dsl.task_library import default_tasks

    tasks = default_tasks().select(args.tasks)  # the bench's own selection and order
    trials = make_trials(tasks, args.trials)
    items = []
    for k, trial in enumerate(trials):
        order = ENGINES if k % 2 == 0 else tuple(reversed(ENGINES))
        items += [(trial, engine) for engine in order]

    started = time.perf_counter()
    records: dict[str, list[dict]] = {engine: [] for engine in ENGINES}
    for record in run_local(items, TrialConfig(), args.workers, fn=_paired_trial):
        records[record["engine"]].append(record)
    elapsed = time.perf_counter() - started

    rows = _summary(records)
    print(f"{len(trials)} trials on each engine, {args.workers} workers, {elapsed:.0f} s in all")
    print("| family | trials | pybullet ok | mujoco ok | pybullet wall s | mujoco wall s | mujoco cheaper |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for family, row in rows.items():
        print(
            f"| {family} | {row['trials']} | {row['pybullet_ok']} | {row['mujoco_ok']} | "
            f"{row['pybullet_wall']:.2f} | {row['mujoco_wall']:.2f} | {row['ratio']:.2f}x |"
        )
    if args.json:
        out = {
            "command": "python benchmarks/engine_pair.py "
            + " ".join(f"--{k.replace('_', '-')} {v}" for k, v in vars(args).items() if k != "json"),
            "machine": platform.platform(),
            "python": platform.python_version(),
            "elapsed_s": round(elapsed, 1),
            "summary": rows,
            "records": records,
        }
        with open(args.json, "w") as handle:
            json.dump(out, handle, indent=1)


def _paired_trial(item, config) -> dict:
    """One (trial, engine) item, in a worker: the bench's run_trial on that engine."""
    from dataclasses import replace

    from clasp_cli.bench.runner import run_trial

    trial, engine = item
    record = run_trial(trial, replace(config, backend=engine))
    record["engine"] = engine
    return record


def _summary(records: dict[str, list[dict]]) -> dict[str, dict]:
    by_family: dict[str, dict[str, list[dict]]] = defaultdict(lambda: {e: [] for e in ENGINES})
    for engine, rows in records.items():
        for record in rows:
            family = record["task"].split("-")[0]
            by_family[family][engine].append(record)
            by_family["all"][engine].append(record)
    out = {}
    for family in sorted(by_family, key=lambda f: (f == "all", f)):
        runs = by_family[family]
        walls = {e: statistics.fmean(r["wall_time"] for r in runs[e]) for e in ENGINES}
        out[family] = {
            "trials": len(runs["pybullet"]),
            "pybullet_ok": sum(bool(r["success"]) for r in runs["pybullet"]),
            "mujoco_ok": sum(bool(r["success"]) for r in runs["mujoco"]),
            "pybullet_wall": round(walls["pybullet"], 3),
            "mujoco_wall": round(walls["mujoco"], 3),
            "ratio": round(walls["pybullet"] / walls["mujoco"], 3),
        }
    return out


if __name__ == "__main__":
    main()
