"""Do the embedded planner's plans for the hand-written cases succeed when executed in simulation?

    python benchmarks/planner_execution.py [--resolution 4] [--limit N] [--json out.json]

For every case in tests/data/planner_cases*.yaml that expects a plan and whose instruction resolves to a
task file (its success criterion), plan the instruction with the embedded planner against the episode's
own oracle keypoints, execute it, and judge it with the task's criterion. Cases whose instruction names
no task ("fold the towel neatly" resolves; "fold it into a tiny square" may not) are counted apart.
Prints the success fraction per case category.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--resolution", type=float, default=4.0, help="cloth node spacing, cm")
    parser.add_argument("--limit", type=int, default=None)
    parser.add_argument("--json", default=None)
    args = parser.parse_args()

    from planner_cases import load_cases

    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.episode import EpisodeSpec, run_episode
    from clasp_cli.planning import resolve_task

    library = default_tasks()
    cases = [c for f in sorted((ROOT / "tests" / "data").glob("planner_cases*.yaml")) for c in load_cases(f)]
    cases = [c for c in cases if c.expected is not None][: args.limit]
    rows: dict[str, list[int]] = defaultdict(lambda: [0, 0, 0])  # cases, resolved, succeeded
    records = []
    start = time.perf_counter()
    for index, case in enumerate(cases):
        task = resolve_task(case.instruction, case.garment, library)
        row = rows[case.category]
        row[0] += 1
        if task is None:
            records.append({"id": case.id, "resolved": False})
            continue
        row[1] += 1
        result = run_episode(
            EpisodeSpec(
                task=library[task.id],
                instruction=case.instruction,
                seed=index,
                resolution=args.resolution / 100,
            )
        )
        row[2] += bool(result.success)
        records.append({"id": case.id, "task": task.id, "success": result.success, "reason": result.reason})
        print(
            f"{case.id:28s} {task.id:28s} {'ok' if result.success else 'FAIL'}  {result.reason[:70]}",
            file=sys.stderr,
        )
    total = [sum(r[i] for r in rows.values()) for i in range(3)]
    print("| category | cases | resolved to a task | executed to success (of resolved) |")
    print("|---|---:|---:|---:|")
    for category, (n, resolved, ok) in sorted(rows.items()) + [("all", tuple(total))]:
        share = f"{ok / resolved:.1%}" if resolved else "n/a"
        print(f"| {category} | {n} | {resolved} | {ok}/{resolved} ({share}) |")
    print(f"\n{time.perf_counter() - start:.0f} s, cloth node spacing {args.resolution} cm")
    if args.json:
        Path(args.json).write_text(json.dumps({"rows": rows, "records": records}, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
