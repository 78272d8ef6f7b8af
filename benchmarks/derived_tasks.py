"""Instructions without a task file, run end to end with a derived success criterion (issue 13).

    python benchmarks/derived_tasks.py [--seeds 10] [--resolution CM] [-o FILE.jsonl] [--resume]

For each instruction (default: the ones below, none of which a task file asks for) and seed, derive the
task from the instruction on the drawn garment instance (clasp_cli/planning/derive.py), plan it with the
embedded planner on oracle keypoints, run the closed-loop episode in PyBullet and judge it with the
derived criterion. One JSON line per episode (appended and flushed as it finishes; --resume skips the
(instruction, seed) pairs already in the file); then a table of successes per instruction.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
INSTRUCTIONS = (
    "fold the towel diagonally from the bottom right corner",
    "fold the towel lengthwise",
    "fold the right third of the skirt over",
    "fold the bottom third of the skirt up",
    "hang the T-shirt by the shoulders",
    "get the wrinkles out of the towel",
)
BASE_SEED = 7000  # seeds 7000.. are used by no other bench here


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seeds", type=int, default=10)
    parser.add_argument("--resolution", type=float, default=None, help="cloth node spacing, cm")
    parser.add_argument("-o", "--output", type=Path, default=ROOT / "docs" / "bench" / "derived-tasks.jsonl")
    parser.add_argument("--resume", action="store_true")
    parser.add_argument("--instruction", action="append", help="instead of the default list")
    args = parser.parse_args()

    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.episode import EpisodeSpec, run_episode
    from clasp_cli.planning.derive import derive_task, instance_flat_points
    from clasp_cli.provenance import provenance

    instructions = tuple(args.instruction or INSTRUCTIONS)
    done: set[tuple[str, int]] = set()
    if args.output.exists():
        if not args.resume:
            print(f"{args.output} exists: pass --resume to continue it, or remove it", file=sys.stderr)
            return 2
        for line in args.output.read_text().splitlines():
            if line.strip():
                record = json.loads(line)
                done.add((record["instruction"], record["seed"]))
    args.output.parent.mkdir(parents=True, exist_ok=True)
    library = default_tasks()
    with args.output.open("a") as out:
        for instruction in instructions:
            for seed in range(BASE_SEED, BASE_SEED + args.seeds):
                if (instruction, seed) in done:
                    continue
                started = time.perf_counter()
                derived = derive_task(instruction, None, library, instance_flat_points(seed))
                spec = EpisodeSpec(
                    task=derived.loaded,
                    instruction=instruction,
                    seed=seed,
                    keypoints="oracle",
                    resolution=None if args.resolution is None else args.resolution / 100,
                )
                result = run_episode(spec)
                record = {
                    "instruction": instruction,
                    "seed": seed,
                    "task": result.task,
                    "criterion_source": result.criterion_source,
                    "variant": result.variant,
                    "success": result.success,
                    "reason": result.reason,
                    "stage": result.stage,
                    "metric": result.metric,
                    "plan": result.plan_text,
                    "wall_s": round(time.perf_counter() - started, 2),
                    "versions": provenance(),
                }
                out.write(json.dumps(record) + "\n")
                out.flush()
                os.fsync(out.fileno())
                verdict = "ok" if result.success else "FAILED"
                print(f"{instruction!r} seed {seed}: {verdict} ({result.reason})", file=sys.stderr)
    rows: dict[str, list[int]] = defaultdict(lambda: [0, 0])
    for line in args.output.read_text().splitlines():
        record = json.loads(line)
        if record["instruction"] in instructions:
            rows[record["instruction"]][0] += 1
            rows[record["instruction"]][1] += bool(record["success"])
    print("| instruction (no task file) | episodes | success |\n|---|---:|---:|")
    for instruction in instructions:
        n, ok = rows[instruction]
        print(f"| {instruction} | {n} | {ok}/{n} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
