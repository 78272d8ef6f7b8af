"""The physics backends side by side: speed, stability and determinism on the same meshes and motions.

    python benchmarks/backend_speed.py                          # towel and T-shirt, 25 mm
    python benchmarks/backend_speed.py --garments tshirt --repeats 3 --json out.json

For each garment, scenario and backend, one fresh scene (its own worker process, as episodes run) plays
the same motion at the backend's own time step:
- resting: 2 s on the table;
- lifted: a corner grasped and lifted 0.4 m in 1 s, held 1 s;
- folded: the bottom edge carried over onto the top edge in 1.6 s, released, 1 s of settling.
Real-time factor = simulated seconds / wall seconds (higher is faster); "stable" = the stability guard
passed; "deterministic" = a second fresh scene gave bit-identical nodes. Backends alternate scenario by
scenario so that load from other processes hits both alike; the ratio column is MuJoCo over PyBullet in
the same run.
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np

from clasp_cli.garments import make_garment
from clasp_cli.sim import ClothScene
from clasp_cli.sim.backends import BACKENDS, available
from clasp_cli.sim.initial import smooth_path

EDGES = {  # (lifted corner, its neighbour on the same edge, the opposite edge's two corners)
    "towel": ("bottom left", "bottom right", "top left", "top right"),
    "tshirt": ("left hem", "right hem", "left shoulder", "right shoulder"),
    "trousers": ("left leg", "right leg", "top left", "top right"),
    "skirt": ("bottom left", "bottom right", "top left", "top right"),
}


def _steps(scene: ClothScene, seconds: float) -> int:
    return max(1, round(seconds / scene.dt))


def play(scene: ClothScene, scenario: str) -> float:
    """Run the scenario; returns the simulated seconds."""
    start = scene.steps
    k = scene.garment.keypoint_positions(scene.node_positions())
    a, b, c, d = (k[n] for n in EDGES[scene.garment.category])
    if scenario == "resting":
        scene.step(_steps(scene, 2.0))
    elif scenario == "lifted":
        scene.grasp("left", a, 0.02)
        scene.follow({"left": smooth_path(a, a + [0.0, 0.0, 0.4], _steps(scene, 1.0))})
        scene.step(_steps(scene, 1.0))
    else:
        scene.grasp("left", a, 0.02), scene.grasp("right", b, 0.02)
        t = np.linspace(0.0, 1.0, _steps(scene, 0.8))[:, None]

        def arc(p, q):
            top = (p + q) / 2 + [0.0, 0.0, 0.15]
            return np.concatenate([p + (top - p) * t, top + (q + [0.0, 0.0, 0.02] - top) * t])

        scene.follow({"left": arc(a, c), "right": arc(b, d)})
        scene.release("left"), scene.release("right")
        scene.step(_steps(scene, 1.0))
    return (scene.steps - start) * scene.dt


def measure(category: str, backend: str, scenario: str, repeats: int) -> dict:
    mesh = make_garment(category, 0)
    walls, finals, ok = [], [], True
    for _ in range(repeats + 1):  # one extra run: the determinism check
        with ClothScene(None, mesh, "flat", seed=0, backend=backend) as scene:
            t0 = time.perf_counter()
            simulated = play(scene, scenario)
            walls.append(time.perf_counter() - t0)
            finals.append(scene.node_positions().tobytes())
            ok &= scene.status.ok
    wall = float(np.median(walls))
    return {
        "garment": category,
        "nodes": mesh.num_nodes,
        "scenario": scenario,
        "backend": backend,
        "dt": 1.0 / round(1.0 / ClothScene(None, mesh, backend=backend, isolated=False).dt),
        "simulated_s": simulated,
        "wall_s": wall,
        "real_time_factor": simulated / wall,
        "stable": bool(ok),
        "deterministic": len(set(finals)) == 1,
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--garments", default="towel,tshirt")
    ap.add_argument("--scenarios", default="resting,lifted,folded")
    ap.add_argument("--repeats", type=int, default=2, help="timed runs per cell (the median is kept)")
    ap.add_argument("--json", default="")
    args = ap.parse_args()
    backends = [b for b in BACKENDS if available(b)]
    rows = []
    for g in args.garments.split(","):
        for s in args.scenarios.split(","):
            for b in backends:
                rows.append(measure(g, b, s, args.repeats))
    print(f"machine: {platform.machine()}, {platform.python_version()}; backends: {', '.join(backends)}")
    print("| garment (nodes) | scenario | " + " | ".join(f"{b} RTF (dt)" for b in backends)
          + " | ratio | stable | deterministic |")  # fmt: skip
    print("|---|---|" + "---|" * len(backends) + "---|---|---|")
    for g in args.garments.split(","):
        for s in args.scenarios.split(","):
            cells = [r for r in rows if r["garment"] == g and r["scenario"] == s]
            rtf = {r["backend"]: r for r in cells}
            ratio = (
                rtf["mujoco"]["real_time_factor"] / rtf["pybullet"]["real_time_factor"]
                if {"mujoco", "pybullet"} <= set(rtf)
                else float("nan")
            )
            speeds = " | ".join(f"{r['real_time_factor']:.2f} (1/{round(1 / r['dt'])})" for r in cells)
            stable = ", ".join(f"{r['backend']} {'yes' if r['stable'] else 'NO'}" for r in cells)
            same = ", ".join(f"{r['backend']} {'yes' if r['deterministic'] else 'NO'}" for r in cells)
            print(f"| {g} ({cells[0]['nodes']}) | {s} | {speeds} | {ratio:.2f}x | {stable} | {same} |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
