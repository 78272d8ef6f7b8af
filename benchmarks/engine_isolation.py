"""Episodes with the engine in a worker process of its own against the engine in this process.

    python benchmarks/engine_isolation.py [--backend mujoco] [--tasks 'fold-towel,hang-skirt'] [--seeds 3]
                                          [--json out.json]

For every task and seed, the same episode runs both ways back to back (the order alternating from one
pair to the next, so a load that drifts hits both alike); prints the mean wall time per task each way,
their ratio, and whether the two records agree (success, metric, simulation steps). Oracle keypoints.
The result decides `Backend.isolate` (clasp_cli/sim/backends.py): where the records agree, in-process is
the cheaper default.
"""

from __future__ import annotations

import argparse
import json
import platform
import subprocess
import time

import numpy as np


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--backend", default="mujoco")
    parser.add_argument(
        "--tasks", default="fold-towel,fold-tshirt-thirds,hang-skirt,place-trousers,flatten-towel"
    )
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--json", default=None, help="write the measurements here")
    args = parser.parse_args()

    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.episode import EpisodeSpec, run_episode
    from clasp_cli.sim.scene import ClothScene

    def episode(loaded, seed: int, isolated: bool):
        def make(task, mesh, state, s):
            return ClothScene(task.scene, mesh, state, seed=s, backend=args.backend, isolated=isolated)

        spec = EpisodeSpec(
            task=loaded, instruction=loaded.task.instructions[0], seed=seed, backend=args.backend
        )
        start = time.perf_counter()
        result = run_episode(spec, make_scene=make)
        return time.perf_counter() - start, (result.success, result.metric, result.sim_steps)

    rows, pair = [], 0
    for loaded in default_tasks().select(args.tasks):
        walls: dict[bool, list[float]] = {True: [], False: []}
        agree = True
        for seed in range(args.seeds):
            order = (True, False) if pair % 2 == 0 else (False, True)
            pair += 1
            outcome = {}
            for isolated in order:
                wall, outcome[isolated] = episode(loaded, seed, isolated)
                walls[isolated].append(wall)
            agree &= outcome[True] == outcome[False]
        row = {
            "task": loaded.task.id,
            "isolated_s": float(np.mean(walls[True])),
            "in_process_s": float(np.mean(walls[False])),
            "records_agree": bool(agree),
        }
        row["ratio"] = row["isolated_s"] / row["in_process_s"]
        rows.append(row)
        print(f"{row['task']:28s} isolated {row['isolated_s']:6.2f} s  in-process "
              f"{row['in_process_s']:6.2f} s  {row['ratio']:.2f}x  records agree: {row['records_agree']}",
              flush=True)  # fmt: skip
    total_iso = sum(r["isolated_s"] for r in rows)
    total_in = sum(r["in_process_s"] for r in rows)
    agree = all(r["records_agree"] for r in rows)
    print(f"all: {total_iso / total_in:.2f}x (mean episode {total_iso / len(rows):.2f} -> "
          f"{total_in / len(rows):.2f} s), records agree: {agree}")  # fmt: skip
    if args.json:
        commit = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True
        ).stdout
        meta = {"backend": args.backend, "seeds": args.seeds, "commit": commit.strip(),
                "machine": platform.machine(), "python": platform.python_version()}  # fmt: skip
        with open(args.json, "w") as f:
            json.dump({"meta": meta, "rows": rows}, f, indent=1)


if __name__ == "__main__":
    main()
