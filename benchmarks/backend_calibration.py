"""How the MuJoCo cloth compares with the PyBullet cloth on four physical behaviours.

    python benchmarks/backend_calibration.py                      # towel and T-shirt, both backends
    python benchmarks/backend_calibration.py --young 5e4,2e5 --json out.json

For each garment and backend (and each MuJoCo Young's modulus given):
- rest: mean node height of the flat garment after 1 s on the table (m);
- hang stretch: two corners of the top edge lifted 0.6 m and held 1.5 s; the garment's hanging length
  (highest minus lowest node) over its flat length along y, and the worst edge's stretch;
- swing: the hanging garment then carried 0.3 m sideways in 0.5 s and stopped; how far its lowest nodes
  swing past the stopping point in the first and the last half second of the following 1.5 s (m);
- drag: a corner grasped and moved 15 cm along the table at 0.15 m/s; how far the opposite corner moved (m);
- fold spacing: the bottom edge laid onto the top edge (a half fold); median height of the top layer
  above the bottom layer's (m).
Wall times are printed too; they are not a speed benchmark (benchmarks/backend_speed.py is).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import time

import numpy as np

from clasp_cli.garments import make_garment
from clasp_cli.sim import ClothScene
from clasp_cli.sim.initial import smooth_path
from clasp_cli.sim.params import MujocoParams

CORNERS = {
    "towel": ("top left", "top right", "bottom left", "bottom right"),
    "tshirt": ("left shoulder", "right shoulder", "left hem", "right hem"),
    "skirt": ("left waist", "right waist", "left hem", "right hem"),
    "trousers": ("left waist", "right waist", "left leg outer", "right leg outer"),
}


def _scene(category: str, backend: str, young: float | None, drag: float | None = None) -> ClothScene:
    mj = MujocoParams() if young is None else dataclasses.replace(MujocoParams(), young=young)
    mj = mj if drag is None else dataclasses.replace(mj, drag=drag)
    mesh = make_garment(category, 0)
    return ClothScene(None, mesh, "flat", seed=0, backend=backend, isolated=False, mujoco_params=mj)


def _named(scene: ClothScene) -> dict[str, np.ndarray]:
    return scene.garment.keypoint_positions(scene.node_positions())


def _edges(scene: ClothScene) -> tuple[np.ndarray, np.ndarray]:
    f = scene.garment.faces
    e = np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]])
    return e, np.linalg.norm(scene.garment.vertices[e[:, 0]] - scene.garment.vertices[e[:, 1]], axis=1)


def measure(category: str, backend: str, young: float | None = None, drag: float | None = None) -> dict:
    a_name, b_name, c_name, d_name = CORNERS[category]
    out: dict = {"garment": category, "backend": backend, "young": young, "drag": drag}
    with _scene(category, backend, young, drag) as scene:
        t0 = time.perf_counter()
        scene.settle(1.0)
        out["rest_z"] = float(scene.node_positions()[:, 2].mean())
        k = _named(scene)
        a, b = k[a_name], k[b_name]
        flat_len = float(np.ptp(scene.garment.vertices[:, 1]))
        scene.grasp("left", a, 0.02), scene.grasp("right", b, 0.02)
        n = round(1.0 / scene.dt)
        up = [0.0, 0.0, 0.6]
        scene.follow({"left": smooth_path(a, a + up, n), "right": smooth_path(b, b + up, n)})
        scene.settle(1.5)
        nodes = scene.node_positions()
        e, rest = _edges(scene)
        out["hang_ratio"] = float(np.ptp(nodes[:, 2]) / flat_len)
        out["hang_max_edge"] = float((np.linalg.norm(nodes[e[:, 0]] - nodes[e[:, 1]], axis=1) / rest).max())
        out["hang_ok"] = scene.status.ok
        out["wall_hang_s"] = time.perf_counter() - t0
        # swing: carry the hanging garment 0.3 m along y in 0.5 s, stop, and watch its bottom swing
        here = {"left": a + up, "right": b + up}
        m = round(0.5 / scene.dt)
        scene.follow({arm: smooth_path(p, p + [0.0, 0.3, 0.0], m) for arm, p in here.items()})
        stop_y = float(here["left"][1] + 0.3)
        lows, trace = scene.node_positions()[:, 2].argsort()[:10], []
        for _ in range(round(1.5 / (4 * scene.dt))):
            scene.step(4)
            trace.append(float(scene.node_positions()[lows, 1].mean()) - stop_y)
        trace = np.asarray(trace)
        out["swing_first_m"] = float(np.abs(trace[: len(trace) // 3]).max())
        out["swing_last_m"] = float(np.abs(trace[-len(trace) // 3 :]).max())
    with _scene(category, backend, young, drag) as scene:
        scene.settle(0.5)
        k = _named(scene)
        c, far = k[c_name], k[b_name]
        scene.grasp("left", c, 0.02)
        n = round(1.0 / scene.dt)
        scene.follow({"left": smooth_path(c, c + [0.15, 0.0, 0.0], n)})
        scene.settle(0.5)
        out["drag_far_corner_m"] = float(np.linalg.norm(_named(scene)[b_name][:2] - far[:2]))
        out["drag_ok"] = scene.status.ok
    with _scene(category, backend, young, drag) as scene:
        scene.settle(0.5)
        k = _named(scene)
        c, d, a, b = k[c_name], k[d_name], k[a_name], k[b_name]
        scene.grasp("left", c, 0.02), scene.grasp("right", d, 0.02)

        def arc(p, q):
            top = (p + q) / 2 + [0, 0, 0.15]
            t = np.linspace(0, 1, round(0.8 / scene.dt))[:, None]
            return np.concatenate([p + (top - p) * t, top + (q + [0, 0, 0.02] - top) * t])

        scene.follow({"left": arc(c, a), "right": arc(d, b)})
        scene.release("left"), scene.release("right")
        scene.settle(1.5)
        z = scene.node_positions()[:, 2]
        low = z < z.min() + 0.003
        out["fold_layer_gap_m"] = float(np.median(z[~low]) - np.median(z[low])) if (~low).any() else 0.0
        out["fold_ok"] = scene.status.ok
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--garments", default="towel,tshirt")
    ap.add_argument("--young", default="", help="MuJoCo Young's moduli to try (default: the shipped one)")
    ap.add_argument("--drag", default="", help="MuJoCo node drags (1/s) to try (default: the shipped one)")
    ap.add_argument("--json", default="")
    args = ap.parse_args()
    rows = []
    youngs = [float(y) for y in args.young.split(",") if y] or [None]
    for g in args.garments.split(","):
        rows.append(measure(g, "pybullet"))
        drags = [float(d) for d in args.drag.split(",") if d] or [None]
        for y in youngs:
            for d in drags:
                rows.append(measure(g, "mujoco", y, d))
    cols = ["garment", "backend", "young", "drag", "rest_z", "hang_ratio", "hang_max_edge",
            "swing_first_m", "swing_last_m", "drag_far_corner_m", "fold_layer_gap_m",
            "hang_ok", "drag_ok", "fold_ok"]  # fmt: skip
    print("| " + " | ".join(cols) + " |")
    print("|" + "---|" * len(cols))
    for r in rows:
        mj = r["backend"] == "mujoco"
        young = r["young"] if r["young"] is not None else (MujocoParams().young if mj else "")
        drag = r["drag"] if r["drag"] is not None else (MujocoParams().drag if mj else "")
        cells = [r["garment"], r["backend"], young, drag] + [r[c] for c in cols[4:]]
        print("| " + " | ".join(f"{c:.4g}" if isinstance(c, float) else str(c) for c in cells) + " |")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
