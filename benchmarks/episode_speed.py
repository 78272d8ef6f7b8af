"""End-to-end time of one episode per task (default: fold-towel), stage by stage.

    python benchmarks/episode_speed.py [--tasks fold-towel,hang-towel] [--seeds 3] [--json out.json]

Prints a table of wall time per stage (setup, observe, plan, validate, execute, evaluate), simulation
steps and steps per second, averaged over seeds. Run it on an otherwise idle machine.
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--tasks", default="fold-towel")
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--json", default=None, help="write the measurements here")
    args = parser.parse_args()

    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.episode import EpisodeSpec, run_episode

    rows = []
    for loaded in default_tasks().select(args.tasks):
        runs = []
        for seed in range(args.seeds):
            start = time.perf_counter()
            result = run_episode(EpisodeSpec(task=loaded, instruction=loaded.task.instructions[0], seed=seed))
            runs.append((time.perf_counter() - start, result))
        timings = {k: float(np.mean([r.timings.get(k, 0.0) for _, r in runs])) for k in runs[0][1].timings}
        steps = float(np.mean([r.sim_steps for _, r in runs]))
        wall = float(np.mean([w for w, _ in runs]))
        rows.append(
            {
                "task": loaded.task.id,
                "wall_s": wall,
                "sim_steps": steps,
                "steps_per_s": steps / max(timings.get("execute", 1e-9), 1e-9),
                "successes": sum(r.success for _, r in runs),
                "runs": len(runs),
                "stages_s": timings,
            }
        )
    machine = (
        f"{platform.processor() or platform.machine()}, {__import__('os').cpu_count()} cores, "
        f"Python {platform.python_version()}"
    )
    print(f"machine: {machine}")
    print("| task | wall (s) | setup | observe | plan | execute | evaluate | sim steps | steps/s | success |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        s = r["stages_s"]
        print(
            f"| {r['task']} | {r['wall_s']:.1f} | {s.get('setup', 0):.2f} | {s.get('observe', 0):.2f} | "
            f"{s.get('plan', 0):.2f} | {s.get('execute', 0):.1f} | {s.get('evaluate', 0):.2f} | "
            f"{r['sim_steps']:.0f} | {r['steps_per_s']:.0f} | {r['successes']}/{r['runs']} |"
        )
    if args.json:
        with open(args.json, "w") as handle:
            json.dump({"machine": machine, "rows": rows}, handle, indent=2)


if __name__ == "__main__":
    main()
