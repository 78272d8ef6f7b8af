"""Scratch probe: how far held nodes trail a 1.2 m/s lift of a towel held by two corners, per grasp
solref (and an optional <option><flag .../>).

    python benchmarks/mujoco_probes/grasp_lag.py "0.034 1" ""      # the time-constant form: ~6.4 cm
    python benchmarks/mujoco_probes/grasp_lag.py "-1e5 -300" ""    # stiffness/damping, shipped: ~2.9 mm
"""

import dataclasses
import sys
import time

import numpy as np

import clasp_cli.sim.mujoco_physics as mp
from clasp_cli.garments import make_garment
from clasp_cli.sim import ClothScene
from clasp_cli.sim.initial import smooth_path
from clasp_cli.sim.params import GuardLimits, MujocoParams

solref, flag = sys.argv[1], sys.argv[2]
orig = mp.model_xml
if flag:
    mp.model_xml = lambda s: orig(s).replace("<worldbody>", f"<option><flag {flag}/></option><worldbody>", 1)
g = make_garment(sys.argv[3] if len(sys.argv) > 3 else "towel", 0)
f = g.faces
e = np.unique(np.sort(np.concatenate([f[:, [0, 1]], f[:, [1, 2]], f[:, [2, 0]]]), axis=1), axis=0)
mj = dataclasses.replace(MujocoParams(), grasp_solref=solref)
with ClothScene(
    None,
    g,
    backend="mujoco",
    isolated=False,
    mujoco_params=mj,
    limits=GuardLimits(min_z=-0.045, max_grasp_lag=1),
) as s:
    s.settle(0.5)
    names = list(g.keypoint_vertices)
    k = g.keypoint_positions(s.node_positions())
    a, b = k[names[0]], k[names[1]]
    s.grasp("left", a, 0.02)
    s.grasp("right", b, 0.02)
    n = round(1 / s.dt)
    t = time.time()
    lag = 0
    for p in zip(smooth_path(a, a + [0, 0, 0.6], n), smooth_path(b, b + [0, 0, 0.6], n), strict=False):
        s.follow({"left": p[0][None], "right": p[1][None]})
        ph = s._engine._physics
        lag = max(lag, ph._grippers.worst_lag(s.node_positions())[1])
    s.settle(1.5)
    z = s.node_positions()[:, 2]
    nodes = s.node_positions()
    r = np.linalg.norm(nodes[e[:, 0]] - nodes[e[:, 1]], axis=1) / np.linalg.norm(
        g.vertices[e[:, 0]] - g.vertices[e[:, 1]], axis=1
    )
    print(
        sys.argv[1:],
        "maxlag",
        round(lag, 4),
        "end lag",
        round(ph._grippers.worst_lag(nodes)[1], 4),
        "hang len",
        np.ptp(z).round(3),
        "strain",
        np.percentile(r, [50, 99, 100]).round(2),
        "wall",
        round(time.time() - t, 2),
        s.status.ok,
    )
