"""End-to-end cost of episodes per task family, stage by stage, and against another checkout.

    python benchmarks/episode_speed.py [--tasks 'fold-towel,hang-towel'] [--trials 2]
                                       [--backend pybullet] [--compare REF] [--json out.json]

Every episode runs in a worker process (one thread, as a bench worker: the thread variables are set
before numpy loads) that is kept for all of that checkout's episodes. With `--compare REF` (another
checkout of this repository, e.g. `git worktree add /tmp/before <commit>`), the same task and seed run in
REF's worker and in this one back to back, the order swapped from one pair to the next so that a drifting
load meets both alike; the tasks are those both checkouts define. Prints per task family the mean wall
time and simulation steps per episode and the successes each way, and the ratio of the total wall times.
Trial i of a task is `clasp bench`'s trial i (its seed and garment instance); oracle keypoints, the task's
first instruction.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parents[1]


def serve() -> None:
    """Worker: answers one JSON request a line on stdin ({"list": pattern} or {"task", "seed", "backend"})."""
    import clasp_cli
    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.episode import EpisodeSpec, run_episode

    tasks = default_tasks()
    out = sys.stdout
    out.write(json.dumps({"ready": str(Path(clasp_cli.__file__).resolve().parents[1])}) + "\n")
    out.flush()
    for line in sys.stdin:
        request = json.loads(line)
        if "list" in request:
            answer: dict = {"tasks": [t.task.id for t in tasks.select(request["list"])]}
        else:
            loaded = tasks[request["task"]]
            spec = EpisodeSpec(
                task=loaded,
                instruction=loaded.task.instructions[0],
                seed=request["seed"],
                backend=request["backend"],
            )
            start = time.perf_counter()
            result = run_episode(spec)
            answer = {
                "wall_s": time.perf_counter() - start,
                "sim_steps": int(result.sim_steps),
                "success": bool(result.success),
                "metric": result.metric,
                "stages_s": dict(result.timings),
            }
        out.write(json.dumps(answer) + "\n")
        out.flush()


class Worker:
    """A checkout's episode worker process."""

    def __init__(self, checkout: Path):
        from clasp_cli.bench.runner import THREAD_VARIABLES  # what a bench worker sets

        env = dict(os.environ, PYTHONPATH=str(checkout), PYTHONHASHSEED="0")
        env.update({name: "1" for name in THREAD_VARIABLES})
        self.process = subprocess.Popen(
            [sys.executable, str(Path(__file__).resolve()), "--serve"],
            cwd=checkout,
            env=env,
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
        )
        ready = json.loads(self._read())
        if Path(ready["ready"]) != checkout:
            raise SystemExit(f"{checkout}: its worker imported clasp_cli from {ready['ready']}")
        self.checkout = checkout

    def _read(self) -> str:
        line = self.process.stdout.readline() if self.process.stdout else ""
        if not line:
            raise SystemExit(f"the worker of {getattr(self, 'checkout', '?')} stopped (see its stderr)")
        return line

    def ask(self, request: dict) -> dict:
        assert self.process.stdin is not None
        self.process.stdin.write(json.dumps(request) + "\n")
        self.process.stdin.flush()
        return json.loads(self._read())

    def close(self) -> None:
        if self.process.stdin:
            self.process.stdin.close()
        self.process.wait(timeout=60)


def family(task_id: str) -> str:
    return task_id.split("-", 1)[0]


def summarise(runs: list[dict]) -> dict:
    n = max(len(runs), 1)
    return {
        "episodes": len(runs),
        "wall_s": sum(r["wall_s"] for r in runs) / n,
        "sim_steps": sum(r["sim_steps"] for r in runs) / n,
        "successes": sum(r["success"] for r in runs),
        "execute_s": sum(r["stages_s"].get("execute", 0.0) for r in runs) / n,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--tasks", default="fold-towel,hang-towel,place-towel,flatten-towel")
    parser.add_argument("--trials", type=int, default=2, help="the bench's first N trials of every task")
    parser.add_argument("--backend", default="pybullet")
    parser.add_argument("--compare", default=None, metavar="REF", help="another checkout to run against")
    parser.add_argument("--json", default=None, help="write every episode's measurements here")
    parser.add_argument("--serve", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.serve:
        serve()
        return

    from clasp_cli.bench.trials import trial_seed

    names = ["after"] + (["before"] if args.compare else [])
    checkouts = {"after": HERE}
    if args.compare:
        checkouts["before"] = Path(args.compare).resolve()
    workers = {name: Worker(path) for name, path in checkouts.items()}
    common = None
    for worker in workers.values():
        listed = worker.ask({"list": args.tasks})["tasks"]
        common = listed if common is None else [t for t in common if t in listed]
    if not common:
        raise SystemExit(f"no task matches {args.tasks!r} in every checkout")

    episodes: list[dict] = []
    pair = 0
    for task in common:
        for seed in (trial_seed(task, index) for index in range(args.trials)):
            order = names if pair % 2 == 0 else names[::-1]
            pair += 1
            for name in order:
                answer = workers[name].ask({"task": task, "seed": seed, "backend": args.backend})
                episodes.append({"code": name, "task": task, "seed": seed, **answer})
                print(
                    f"{name:6s} {task} seed {seed}: {answer['wall_s']:.1f} s, {answer['sim_steps']} steps, "
                    f"{'success' if answer['success'] else 'failure'}",
                    file=sys.stderr,
                )
    for worker in workers.values():
        worker.close()

    families = sorted({family(t) for t in common})
    table = {
        name: {
            f: summarise([e for e in episodes if e["code"] == name and family(e["task"]) == f])
            for f in families
        }
        | {"all": summarise([e for e in episodes if e["code"] == name])}
        for name in names
    }
    machine = f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores"
    machine += f", Python {platform.python_version()}"
    print(f"machine: {machine}; backend {args.backend}; {len(common)} tasks x {args.trials} trials")
    print(f"load average at the end: {os.getloadavg()}")
    if args.compare:
        print(
            "| family | episodes | wall s before | wall s after | cheaper | steps before | steps after | "
            "successes before | successes after |"
        )
        print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
        for f in families + ["all"]:
            b, a = table["before"][f], table["after"][f]
            print(
                f"| {f} | {a['episodes']} | {b['wall_s']:.2f} | {a['wall_s']:.2f} | "
                f"{b['wall_s'] / max(a['wall_s'], 1e-9):.2f}x | {b['sim_steps']:.0f} | "
                f"{a['sim_steps']:.0f} | {b['successes']} | {a['successes']} |"
            )
    else:
        print("| family | episodes | wall s | execute s | sim steps | successes |")
        print("|---|---:|---:|---:|---:|---:|")
        for f in families + ["all"]:
            a = table["after"][f]
            print(
                f"| {f} | {a['episodes']} | {a['wall_s']:.2f} | {a['execute_s']:.2f} | "
                f"{a['sim_steps']:.0f} | {a['successes']} |"
            )
    if args.json:
        record = {
            "machine": machine,
            "backend": args.backend,
            "trials": args.trials,
            "checkouts": {k: str(v) for k, v in checkouts.items()},
            "summary": table,
            "episodes": episodes,
        }
        tmp = Path(args.json).with_suffix(".tmp")
        tmp.write_text(json.dumps(record, indent=2))
        tmp.replace(args.json)


if __name__ == "__main__":
    main()
