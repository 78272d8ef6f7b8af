"""Does `clasp bench --workers 2` run twice as fast as one worker? (issue 19)

    python benchmarks/bench_scaling.py [--tasks fold-towel,place-towel] [--trials 4] [--rounds 2]

Runs the same trials (same seeds, garment instances) with 1 and with 2 worker processes, alternating
(1, 2, 1, 2, ...) so that a slow spell of the machine hits both alike, each into a fresh folder; prints
the wall times, the median speed-up and whether both gave the same successes. Run it on an idle machine.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def run(tasks: str, trials: int, workers: int, out: Path) -> tuple[float, list[bool]]:
    command = [sys.executable, "-m", "clasp_cli", "-q", "bench", "--tasks", tasks, "--trials", str(trials),
               "--workers", str(workers), "-o", str(out), "--json"]  # fmt: skip
    started = time.perf_counter()
    subprocess.run(command, check=True, capture_output=True)
    wall = time.perf_counter() - started
    records = [json.loads(line) for line in (out / "results.jsonl").read_text().splitlines() if line]
    return wall, [bool(r["success"]) for r in sorted(records, key=lambda r: (r["task"], r["trial"]))]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--tasks", default="fold-towel,place-towel")
    parser.add_argument("--trials", type=int, default=4)
    parser.add_argument("--rounds", type=int, default=2)
    args = parser.parse_args()
    walls: dict[int, list[float]] = {1: [], 2: []}
    outcomes: dict[int, list[list[bool]]] = {1: [], 2: []}
    with tempfile.TemporaryDirectory() as tmp:
        for round_ in range(args.rounds):
            for workers in (1, 2):
                wall, successes = run(args.tasks, args.trials, workers, Path(tmp) / f"r{round_}-w{workers}")
                walls[workers].append(wall)
                outcomes[workers].append(successes)
                print(f"round {round_ + 1}, {workers} worker(s): {wall:.1f} s", file=sys.stderr)
    ratios = [a / b for a, b in zip(walls[1], walls[2], strict=True)]
    same = all(o == outcomes[1][0] for o in outcomes[1] + outcomes[2])
    print(json.dumps({"tasks": args.tasks, "trials": args.trials, "rounds": args.rounds,
                      "wall_1_worker_s": [round(w, 2) for w in walls[1]],
                      "wall_2_workers_s": [round(w, 2) for w in walls[2]],
                      "speedup_median": round(statistics.median(ratios), 3), "same_successes": same},
                     indent=2))  # fmt: skip
    return 0


if __name__ == "__main__":
    sys.exit(main())
