"""Cloth simulation speed: steps/s and real-time factor by garment and mesh resolution, depth render time,
and the overhead of ClothScene over bare p.stepSimulation() on the same mesh.

    python benchmarks/sim_speed.py                       # all garments at 25 mm
    python benchmarks/sim_speed.py --resolutions 20,25,30,40 --garments towel,tshirt --json out.json

For each (garment, resolution): the garment rests on the table (the common case: folding, flattening) and
is then lifted by a corner (a grasp in progress). "bare" is a PyBullet client in this process stepping the
same mesh with the same parameters and nothing else; "scene" is ClothScene.step / ClothScene.follow
(isolated worker process, node read-out and stability guard every step). Bare and scene chunks alternate,
so load from other processes on a shared machine hits both alike.
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np

from clasp_cli.garments import make_garment
from clasp_cli.garments.topology import edge_list
from clasp_cli.sim import ClothScene
from clasp_cli.sim.initial import flat_pose
from clasp_cli.sim.physics import PhysicsSetup
from clasp_cli.sim.rigid import table_part


class Bare:
    """The same world as ClothScene's, driven with nothing but stepSimulation."""

    def __init__(self, scene: ClothScene):
        import pybullet as p

        from clasp_cli.sim import world

        self.p = p
        setup = PhysicsSetup(
            obj_text=scene.garment.to_obj(flat_pose(scene.garment.vertices, scene.params.margin)),
            mass=scene.params.density * scene.garment.area,
            edges=edge_list(scene.garment.faces),
            parts=[table_part()],
            params=scene.params,
            dt=scene.dt,
        )
        self.client = world.connect(p, setup.dt, setup.params.gravity)
        world.add_rigid(p, self.client, setup.parts, setup.params.table_friction)
        self.cloth = world.load_cloth(p, self.client, setup.obj_text, setup.mass, setup.params)
        self.gripper = p.createMultiBody(0.0, -1, -1, [0.0, 0.0, 0.3], physicsClientId=self.client)

    def step(self, n: int) -> None:
        for _ in range(n):
            self.p.stepSimulation(physicsClientId=self.client)

    def grasp(self, node: int, point: np.ndarray) -> None:
        p = self.p
        p.resetBasePositionAndOrientation(
            self.gripper, point.tolist(), [0, 0, 0, 1], physicsClientId=self.client
        )
        p.createSoftBodyAnchor(self.cloth, node, self.gripper, -1, physicsClientId=self.client)

    def follow(self, path: np.ndarray) -> None:
        p = self.p
        for point in path:
            p.resetBasePositionAndOrientation(
                self.gripper, point.tolist(), [0, 0, 0, 1], physicsClientId=self.client
            )
            p.stepSimulation(physicsClientId=self.client)

    def close(self) -> None:
        self.p.disconnect(physicsClientId=self.client)


def _interleaved(bare_fn, scene_fn, rounds: int) -> tuple[float, float]:
    tb = ts = 0.0
    for _ in range(rounds):
        t = time.perf_counter()
        bare_fn()
        tb += time.perf_counter() - t
        t = time.perf_counter()
        scene_fn()
        ts += time.perf_counter() - t
    return tb, ts


def measure(category: str, spacing: float, steps: int, rounds: int, variant: int = 0) -> dict:
    mesh = make_garment(category, variant, resolution=spacing)
    started = time.perf_counter()
    scene = ClothScene(None, mesh, "flat", seed=0)
    startup = time.perf_counter() - started
    bare = Bare(scene)
    try:
        chunk = max(1, steps // rounds)
        scene.step(chunk)  # both past the first contacts
        bare.step(chunk)
        tb_rest, ts_rest = _interleaved(lambda: bare.step(chunk), lambda: scene.step(chunk), rounds)

        corner = mesh.keypoint_vertices[next(iter(mesh.keypoint_vertices))]
        start = scene.node_positions()[corner]
        assert scene.grasp("left", start, 0.001).ok
        bare.grasp(corner, start)
        path = start + np.linspace(0.0, 0.3, chunk * rounds)[:, None] * np.array([0.0, 0.0, 1.0])
        pieces = np.array_split(path, rounds)
        it_b, it_s = iter(pieces), iter(pieces)
        tb_lift, ts_lift = _interleaved(
            lambda: bare.follow(next(it_b)), lambda: scene.follow({"left": next(it_s)}), rounds
        )
        ok = scene.status.ok
        render = []
        for _ in range(20):
            t = time.perf_counter()
            scene.observe()
            render.append(time.perf_counter() - t)
        n = chunk * rounds
        return {
            "garment": category,
            "variant": variant,
            "spacing_mm": round(spacing * 1000, 1),
            "nodes": mesh.num_nodes,
            "faces": len(mesh.faces),
            "dt": scene.dt,
            "steps": n,
            "stable": ok,
            "startup_s": round(startup, 3),
            "rest_bare_steps_per_s": round(n / tb_rest, 1),
            "rest_scene_steps_per_s": round(n / ts_rest, 1),
            "rest_rtf": round(n / ts_rest * scene.dt, 3),
            "rest_overhead_pct": round(100 * (ts_rest - tb_rest) / tb_rest, 1),
            "lift_bare_steps_per_s": round(n / tb_lift, 1),
            "lift_scene_steps_per_s": round(n / ts_lift, 1),
            "lift_rtf": round(n / ts_lift * scene.dt, 3),
            "lift_overhead_pct": round(100 * (ts_lift - tb_lift) / tb_lift, 1),
            "render_ms": round(1000 * float(np.median(render)), 2),
        }
    finally:
        bare.close()
        scene.close()


COLUMNS = [
    ("garment", "garment"), ("spacing_mm", "mm"), ("nodes", "nodes"), ("dt", "dt"),
    ("rest_scene_steps_per_s", "rest st/s"), ("rest_rtf", "rest RTF"), ("rest_overhead_pct", "rest ovh %"),
    ("lift_scene_steps_per_s", "lift st/s"), ("lift_rtf", "lift RTF"), ("lift_overhead_pct", "lift ovh %"),
    ("render_ms", "render ms"), ("startup_s", "start s"),
]  # fmt: skip


def table(rows: list[dict]) -> str:
    def cell(row, key):
        value = row[key]
        return f"1/{round(1 / value)}" if key == "dt" else str(value)

    lines = ["| " + " | ".join(title for _, title in COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(cell(r, k) for k, _ in COLUMNS) + " |" for r in rows]
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("--garments", default="towel,tshirt,trousers,skirt")
    parser.add_argument("--resolutions", default="25", help="node spacings in mm, comma-separated")
    parser.add_argument("--steps", type=int, default=240, help="steps per measurement (rest and lift each)")
    parser.add_argument("--rounds", type=int, default=6, help="alternating bare/scene chunks per measurement")
    parser.add_argument("--json", dest="json_path", help="also write the rows as JSON here")
    args = parser.parse_args()
    rows = []
    for category in args.garments.split(","):
        for mm in args.resolutions.split(","):
            rows.append(measure(category.strip(), float(mm) / 1000.0, args.steps, args.rounds))
            print(table(rows[-1:]).splitlines()[-1], flush=True)
    print()
    print(f"machine: {platform.machine()}, {platform.system()}, python {platform.python_version()}")
    print(table(rows))
    if args.json_path:
        with open(args.json_path, "w") as handle:
            json.dump({"machine": platform.platform(), "rows": rows}, handle, indent=2)


if __name__ == "__main__":
    main()
