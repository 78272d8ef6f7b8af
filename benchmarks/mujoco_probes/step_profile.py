"""Scratch probe: MuJoCo ms per step of a resting and of a folded towel, its contact count and
MuJoCo's own timers; arguments are text replacements applied to the model XML (A=>B).

    python benchmarks/mujoco_probes/step_profile.py
    python benchmarks/mujoco_probes/step_profile.py 'cone="elliptic"=>cone="pyramidal"'
"""

import sys
import time

import mujoco
import numpy as np

import clasp_cli.sim.mujoco_physics as mp
from clasp_cli.garments import make_garment
from clasp_cli.sim import ClothScene

reps = [r.split("=>") for r in sys.argv[1:]]
orig = mp.model_xml


def x(s):
    out = orig(s)
    for a, b in reps:
        out = out.replace(a, b)
    return out


mp.model_xml = x
g = make_garment("towel", 0)
with ClothScene(None, g, backend="mujoco", isolated=False) as s:
    ph = s._engine._physics
    m, d = ph._m, ph._d
    t = time.time()
    s.step(60)
    rest = (time.time() - t) / 60
    k = g.keypoint_positions(s.node_positions())
    a, b, c, dd = k["top left"], k["top right"], k["bottom left"], k["bottom right"]
    s.grasp("left", c, 0.02)
    s.grasp("right", dd, 0.02)
    tt = np.linspace(0, 1, 60)[:, None]

    def arc(p, q):
        return np.concatenate(
            [
                p + ((p + q) / 2 + [0, 0, 0.15] - p) * tt,
                (p + q) / 2 + [0, 0, 0.15] + (q + [0, 0, 0.02] - (p + q) / 2 - [0, 0, 0.15]) * tt,
            ]
        )

    s.follow({"left": arc(c, a), "right": arc(dd, b)})
    s.release("left")
    s.release("right")
    s.step(30)
    for i in range(len(d.timer)):
        d.timer[i].duration = 0
        d.timer[i].number = 0
    t = time.time()
    s.step(60)
    folded = (time.time() - t) / 60
    print(
        sys.argv[1:],
        "ms/step rest",
        round(rest * 1e3, 2),
        "folded",
        round(folded * 1e3, 2),
        "ncon",
        d.ncon,
        "nefc",
        d.nefc,
    )
    names = [n for n in dir(mujoco.mjtTimer) if n.startswith("mjTIMER")]
    out = {n[8:]: round(d.timer[int(getattr(mujoco.mjtTimer, n))].duration / 60 * 1e3, 2) for n in names}
    print({k: v for k, v in out.items() if v > 0.05})
