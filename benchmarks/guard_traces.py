"""Record node-speed traces of one bench trial for the stability guard's tests.

The guard (clasp_cli/sim/guard.py) must tell an exploding cloth from a harmless snap-back (a stretched
edge let go on the hanger bar: one or two nodes at 20-31 m/s for a step or two). Its tests replay recorded
traces of both instead of trusting a hand-made array. This script runs a bench trial in this process with
the guard's speed limits lifted (the table and workspace checks stay), records every node's speed at
every step, and writes the window of steps around the fastest one.

    python benchmarks/guard_traces.py --task hang-towel --trial 1 --out tests/data/guard/snapback.npz
    python benchmarks/guard_traces.py --task fold-towel-three-times --trial 3 \
        --out tests/data/guard/explosion.npz

The file holds `speeds` (steps x nodes, float16, m/s), `dt`, `first_step` and what produced it.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
from collections import deque
from pathlib import Path

import numpy as np


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task", required=True)
    parser.add_argument("--trial", type=int, default=0)
    parser.add_argument("--seed", type=int, default=0, help="bench base seed")
    parser.add_argument("--backend", default="pybullet")
    parser.add_argument("--before", type=int, default=40, help="steps kept before the fastest one")
    parser.add_argument("--after", type=int, default=40, help="steps kept after it")
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()

    from clasp_cli.bench.trials import trial_seed
    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.episode import EpisodeSpec, choose_variant, run_episode
    from clasp_cli.sim import ClothScene
    from clasp_cli.sim.backends import BACKENDS

    loaded = default_tasks()[args.task]
    seed = trial_seed(args.task, args.trial, args.seed)
    limits = dataclasses.replace(
        BACKENDS[args.backend].limits, max_speed=1e9, explosion_speed=1e9, max_grasp_lag=1e9
    )
    window: deque[np.ndarray] = deque(maxlen=args.before + 1)
    kept: dict = {"peak": -1.0}
    tail: list[np.ndarray] = []
    holder: dict = {}

    def make_scene(task, mesh, state, seed_):
        scene = ClothScene(task.scene, mesh, state, seed=seed_, backend=args.backend, limits=limits,
                           isolated=False)  # fmt: skip
        physics = scene._engine._physics
        original = physics._step_once

        def recording_step():
            original()
            speed = np.linalg.norm(physics._velocities, axis=1).astype(np.float16)
            peak = float(speed.max())
            if peak > kept["peak"]:  # a new fastest step: the window restarts around it
                kept.update(peak=peak, step=physics.steps, before=list(window))
                tail.clear()
                tail.append(speed)
            elif len(tail) <= args.after and tail:
                tail.append(speed)
            window.append(speed)

        physics._step_once = recording_step
        holder["dt"] = physics.dt
        return scene

    spec = EpisodeSpec(task=loaded, instruction=loaded.task.instructions[0], seed=seed,
                       variant=choose_variant(loaded.task.garment, loaded.task.split, seed),
                       backend=args.backend)  # fmt: skip
    result = run_episode(spec, make_scene=make_scene)
    speeds = np.stack(kept["before"] + tail)
    first = kept["step"] - len(kept["before"])
    source = {
        "task": args.task, "trial": args.trial, "seed": seed, "backend": args.backend,
        "outcome": result.reason, "peak_m_s": round(kept["peak"], 2), "peak_step": kept["step"],
    }  # fmt: skip
    args.out.parent.mkdir(parents=True, exist_ok=True)
    np.savez_compressed(args.out, speeds=speeds, dt=holder["dt"], first_step=first,
                        source=json.dumps(source))  # fmt: skip
    print(json.dumps(source | {"steps": len(speeds), "nodes": speeds.shape[1]}))


if __name__ == "__main__":
    main()
