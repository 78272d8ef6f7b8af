"""Scratch probe: a towel dropped from 28 cm onto a 2 cm hanger bar at a given dt; the lowest node
ever and at the end, and the distance of the nearest node to the bar's axis (0.2+ m: it slipped off).

    python benchmarks/mujoco_probes/bar_drop.py 1/60 "" 0.025             # the shipped bar margin
    python benchmarks/mujoco_probes/bar_drop.py 1/60 'margin="0.01"' 0.025
"""

import sys
import time

import numpy as np

import clasp_cli.sim.mujoco_physics as mp
from clasp_cli.dsl.scene import HangerSpec, SceneSpec
from clasp_cli.garments import make_garment
from clasp_cli.sim import ClothScene
from clasp_cli.sim.params import GuardLimits

dt = eval(sys.argv[1])
rep = sys.argv[2] if len(sys.argv) > 2 else ""
orig = mp.model_xml
if rep:
    mp.model_xml = lambda setup: orig(setup).replace("selfcollide=", rep + " selfcollide=")
res = float(sys.argv[3]) if len(sys.argv) > 3 else 0.04
towel = make_garment("towel", 0, resolution=res)
bar = HangerSpec(position=(0.0, 0.0, 0.25), length=0.6, radius=0.01)
with ClothScene(
    SceneSpec(hanger=bar), towel, backend="mujoco", dt=dt, isolated=False, limits=GuardLimits(min_z=-1)
) as scene:
    scene.set_node_positions(scene.node_positions() + [0.0, 0.0, 0.28])
    zmin = 1
    t = time.time()
    for _i in range(int(1.25 / dt)):
        scene.step(1)
        zmin = min(zmin, scene.node_positions()[:, 2].min())
    n = scene.node_positions()
    to_axis = np.hypot(n[:, 1], n[:, 2] - 0.25)
    print(
        sys.argv[1:],
        "wall",
        round(time.time() - t, 2),
        "zmin ever",
        round(zmin, 4),
        "end zmin",
        round(n[:, 2].min(), 4),
        "to axis min",
        round(to_axis.min(), 4),
        "top",
        n[:, 2].max(),
    )
