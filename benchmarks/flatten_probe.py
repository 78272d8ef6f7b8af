"""The scratch probe that chose the flattening lay-out (docs/loop.md, "How the lay-out was chosen").

    python benchmarks/flatten_probe.py GARMENT SEEDS          e.g. tshirt 11,12,13,14,15
    NCYC=1 NPP=0 ORACLE=0 DRAG=0.25 python benchmarks/flatten_probe.py tshirt 11,12,13,14,15

Drives the simulator directly (no planner, no primitives, cosine-profile moves) and, unlike the closed
loop, reads ground truth it is allowed to: the flat mesh's edge length and hanging extent, the hanging
cloth's lowest node, and the true coverage as its stopping test. It measures what the physics allows;
the product estimates every one of those from observations. Parameters are environment variables (see
the block below); each episode prints one JSON line and a garment's run ends with a SUMMARY line.
"""

import json
import os
import sys
import time

import numpy as np

from clasp_cli.dsl.scene import SceneSpec
from clasp_cli.garments import make_garment, variants
from clasp_cli.metrics.coverage import normalized_coverage, particle_radius_for
from clasp_cli.primitives import HOME
from clasp_cli.sim import ClothScene
from clasp_cli.sim.render import project_keypoints


def E(k, d):
    return type(d)(os.environ.get(k, d))


RAD = E("RAD", 0.04)  # grasp radius of the edge grasps
PRAD = E("PRAD", 0.03)  # grasp radius of the pick-and-places
STRETCH = E("STRETCH", 1.0)  # gripper separation / flat edge length
LIFT_V = E("LIFT_V", 0.4)
LAY_V = E("LAY_V", 0.25)
LOW = E("LOW", 0.02)  # release height
PAUSE = E("PAUSE", 0.3)  # pause before opening
RELAX = E("RELAX", 0.0)  # move grippers inward by this (m, each) before release
NCYC = E("NCYC", 3)  # max edge cycles
NPP = E("NPP", 6)  # max pick-and-places
PPTOL = E("PPTOL", 0.025)  # do a pick-and-place only if the worst keypoint is off by more
PPLIFT = E("PPLIFT", 0.08)
# GOAL (stop when the coverage oracle reads >= GOAL) is set below, default 0.92
ORACLE = E("ORACLE", 1)  # 1: stop on coverage; 0: run fixed counts
DEBUG = E("DEBUG", 0)
FLINGV = E("FLINGV", 0.0)  # >0: swing forward by FLINGD at this speed before laying
FLINGD = E("FLINGD", 0.15)
DRAG = E("DRAG", 0.25)  # after laying, drag back this far at LOW before release

PAIRS = {
    "towel": [
        ("top left", "top right"),
        ("bottom left", "bottom right"),
        ("top left", "bottom left"),
        ("top right", "bottom right"),
    ],
    "tshirt": [("left shoulder", "right shoulder"), ("left hem", "right hem")],
    "trousers": [("left waist", "right waist"), ("left leg outer", "right leg outer")],
    "skirt": [("left waist", "right waist"), ("left hem", "right hem")],
}

LOG = []
STATS = []
TOUCH = os.environ.get("TOUCH", "measured")
TOUCHZ = E("TOUCHZ", 0.01)
HK = E("HK", 1.35)
GOAL = E("GOAL", 0.92)


def maxv(scene):
    return float(np.linalg.norm(scene.node_velocities(), axis=1).max())


def move(scene, targets, speed=0.4):
    cur = scene.gripper_positions()
    d = max(np.linalg.norm(targets[a] - cur[a]) for a in targets)
    n = max(2, int(d / speed / scene.dt))
    s = (1 - np.cos(np.linspace(0, np.pi, n))) / 2
    samp = {a: cur[a][None] + (targets[a] - cur[a])[None] * s[:, None] for a in targets}
    if DEBUG > 2:
        hist = []
        for i in range(n):
            scene.follow({a: samp[a][i : i + 1] for a in samp})
            V = np.linalg.norm(scene.node_velocities(), axis=1)
            P = scene.node_positions()
            hist.append(
                (
                    scene.steps,
                    int(V.argmax()),
                    round(float(V.max()), 2),
                    round(float(P[:, 2].min()), 4),
                    int(P[:, 2].argmin()),
                    np.round(samp["left"][i], 3).tolist(),
                )
            )
            if not scene.status.ok:
                print(
                    "      FAILSTEP nodes v>5:",
                    int((V > 5).sum()),
                    "below -0.01:",
                    int((P[:, 2] < -0.01).sum()),
                    "prev pos of worst",
                    hist[-2:] if len(hist) > 1 else None,
                    "held",
                    {a: s.nodes for a, s in scene.gripper_state().items()},
                )
                break
        if not scene.status.ok or max(h[2] for h in hist) > 3:
            for h in hist[-40:]:
                print("      ", h)
    else:
        scene.follow(samp)
    if DEBUG > 1:
        print(
            "    move",
            scene.steps,
            round(maxv(scene), 2),
            round(float(scene.node_positions()[:, 2].min()), 4),
            scene.status.ok,
            scene.status.reason[:60],
        )
    return scene.status.ok


def flat_geom(mesh, pair):
    """cheat: flat edge length and hanging length from the mesh's flat vertices"""
    fa = mesh.vertices[mesh.keypoint_vertices[pair[0]], :2]
    fb = mesh.vertices[mesh.keypoint_vertices[pair[1]], :2]
    L = np.linalg.norm(fb - fa)
    e = (fb - fa) / L
    nrm = np.array([-e[1], e[0]])
    hang = np.abs((mesh.vertices[:, :2] - fa) @ nrm).max()
    return L, hang


def edge_cycle(scene, mesh, pair):
    kp = scene.keypoints_3d()
    a, b = kp[pair[0]].copy(), kp[pair[1]].copy()
    if a[0] > b[0]:
        a, b = b, a
    L, hang = flat_geom(mesh, pair)
    ca, cb = [np.array([p[0], p[1], max(p[2], 0) + 0.002]) for p in (a, b)]
    scene.set_gripper_positions({"left": ca + [0, 0, 0.08], "right": cb + [0, 0, 0.08]})
    scene.set_gripper_positions({"left": ca, "right": cb})
    ra = scene.grasp("left", ca, RAD)
    rb = scene.grasp("right", cb, RAD)
    if DEBUG:
        print("   grasp", len(ra.nodes), len(rb.nodes))
    H = min(0.95, HK * hang + 0.03)
    move(scene, {"left": np.array([a[0], a[1], H]), "right": np.array([b[0], b[1], H])}, LIFT_V)
    half = STRETCH * L / 2
    y0 = hang / 2 + 0.05
    move(scene, {"left": np.array([-half, y0, H]), "right": np.array([half, y0, H])}, 0.3)
    scene.settle(0.4)
    if DEBUG:
        print("   spread v", round(maxv(scene), 2))
    minz = float(scene.node_positions()[:, 2].min())
    ratio = (H - minz) / hang
    STATS.append(ratio)
    if TOUCH == "measured":  # descend until the lowest node is TOUCHZ above the table
        ztouch = H - max(0.0, minz - TOUCHZ)
    else:
        ztouch = min(H, hang + 0.03)
    if DEBUG:
        print("   hang ratio", round(ratio, 3), "minz", round(minz, 3), "ztouch", round(ztouch, 3))
    move(scene, {"left": np.array([-half, y0, ztouch]), "right": np.array([half, y0, ztouch])}, 0.3)
    if FLINGV > 0:
        move(
            scene,
            {"left": np.array([-half, y0 + FLINGD, ztouch]), "right": np.array([half, y0 + FLINGD, ztouch])},
            FLINGV,
        )
        y0 = y0 + FLINGD
    y1 = y0 - (ztouch - LOW)
    move(scene, {"left": np.array([-half, y1, LOW]), "right": np.array([half, y1, LOW])}, LAY_V)
    if DRAG > 0:
        y1 -= DRAG
        move(scene, {"left": np.array([-half, y1, LOW]), "right": np.array([half, y1, LOW])}, 0.1)
    if RELAX > 0:
        move(
            scene,
            {"left": np.array([-half + RELAX, y1, LOW]), "right": np.array([half - RELAX, y1, LOW])},
            0.1,
        )
    scene.settle(PAUSE)
    v0 = maxv(scene)
    scene.release("left")
    scene.release("right")
    scene.step(3)
    if DEBUG:
        print("   release v", round(v0, 2), round(maxv(scene), 2), scene.status.ok)
    g = scene.gripper_positions()
    move(scene, {a: g[a] + [0, 0, 0.1] for a in g}, 0.3)
    scene.set_gripper_positions({a: np.array(HOME[a]) for a in HOME})
    scene.settle(max_seconds=1.5)


def fit_targets(scene, mesh):
    """Rigid 2-D fit (rotation+translation, flat scale known: cheat via mesh) of the flat keypoint
    template to the current keypoints; returns name -> (current xy, target xy)."""
    scene.keypoints_3d()
    names = [n for n in mesh.keypoint_vertices]
    # keypoints_3d names by position for the towel; use the mesh binding for the fit
    cur_b = mesh.keypoint_positions(scene.node_positions())
    P = np.array([mesh.vertices[mesh.keypoint_vertices[n], :2] for n in names])
    Q = np.array([cur_b[n][:2] for n in names])
    best = None
    for refl in (1.0, -1.0):
        Pm = P * [1.0, refl]
        w = np.ones(len(names))
        for _ in range(6):
            pc = (w[:, None] * Pm).sum(0) / w.sum()
            qc = (w[:, None] * Q).sum(0) / w.sum()
            Hm = ((Pm - pc) * w[:, None]).T @ (Q - qc)
            U, S, Vt = np.linalg.svd(Hm)
            D = np.diag([1, np.sign(np.linalg.det(Vt.T @ U.T))])
            R = Vt.T @ D @ U.T
            T = (Pm - pc) @ R.T + qc
            res = np.linalg.norm(T - Q, axis=1)
            w = 1 / np.maximum(res, 0.02)
        score = np.median(res)
        if best is None or score < best[0]:
            best = (score, T)
    T = best[1]
    return {n: (cur_b[n], T[i]) for i, n in enumerate(names)}


def pick_place(scene, src, dst):
    arm = "left" if dst[0] < 0 else "right"
    p = np.array([src[0], src[1], max(src[2], 0) + 0.002])
    scene.set_gripper_positions({arm: p + [0, 0, 0.08]})
    scene.set_gripper_positions({arm: p})
    r = scene.grasp(arm, p, PRAD)
    if not r.ok:
        return
    move(scene, {arm: p + [0, 0, PPLIFT]}, 0.3)
    move(scene, {arm: np.array([dst[0], dst[1], PPLIFT])}, 0.3)
    move(scene, {arm: np.array([dst[0], dst[1], 0.01])}, 0.2)
    scene.settle(0.2)
    scene.release(arm)
    move(scene, {arm: np.array([dst[0], dst[1], 0.1])}, 0.3)
    scene.set_gripper_positions({a: np.array(HOME[a]) for a in HOME})
    scene.settle(max_seconds=1.0)


def choose_pair(scene, g, prefer=None):
    depth = scene.observe()
    kps = project_keypoints(scene.camera, depth, scene.keypoints_3d(), g)
    k3 = scene.keypoints_3d()
    pairs = PAIRS[g] if prefer is None else [PAIRS[g][i] for i in prefer]
    cands = [p for p in pairs if kps.keypoints[p[0]].visible and kps.keypoints[p[1]].visible] or pairs
    return max(cands, key=lambda p: np.linalg.norm(k3[p[0]] - k3[p[1]]))


def episode(g, seed):
    v = int(np.random.default_rng(seed).choice(variants(g, "test")))
    mesh = make_garment(g, v)
    flat = mesh.vertices.copy()
    flat[:, 2] = 0.003
    r = particle_radius_for(flat)

    def cov():
        return normalized_coverage(scene.node_positions(), flat, r)

    t = time.time()
    scene = ClothScene(SceneSpec(), mesh, "crumpled", seed=seed)
    hist = [("init", round(float(cov()), 3))]
    fail = ""
    pe = os.environ.get("PREFER", "default")
    prefer = (
        ([0] if g != "towel" else None)
        if pe == "default"
        else ([int(i) for i in pe.split(",")] if pe else None)
    )
    for _k in range(NCYC):
        pair = choose_pair(scene, g, prefer)
        edge_cycle(scene, mesh, pair)
        if not scene.status.ok:
            fail = scene.status.reason
            break
        hist.append(("E:" + pair[0], round(float(cov()), 3)))
        if ORACLE and hist[-1][1] >= GOAL:
            break
    for _k in range(NPP if not fail else 0):
        if ORACLE and hist[-1][1] >= GOAL:
            break
        tg = fit_targets(scene, mesh)
        name = max(tg, key=lambda n: np.linalg.norm(tg[n][0][:2] - tg[n][1]))
        err = np.linalg.norm(tg[name][0][:2] - tg[name][1])
        if err < PPTOL:
            break
        pick_place(scene, tg[name][0], tg[name][1])
        if not scene.status.ok:
            fail = scene.status.reason
            break
        hist.append(("P:" + name, round(float(cov()), 3)))
        if DEBUG:
            tg2 = fit_targets(scene, mesh)
            print(
                "   pp",
                name,
                "err before",
                round(float(err), 3),
                "after (same target)",
                round(
                    float(
                        np.linalg.norm(
                            scene.garment.keypoint_positions(scene.node_positions())[name][:2] - tg[name][1]
                        )
                    ),
                    3,
                ),
                "after refit",
                round(float(np.linalg.norm(tg2[name][0][:2] - tg2[name][1])), 3),
                "z",
                np.round(tg[name][0][2], 3),
            )
    final = float(cov())
    dt = time.time() - t
    scene.close()
    res = dict(
        g=g,
        seed=seed,
        v=v,
        final=round(final, 3) if not fail else 0.0,
        before_fail=round(final, 3),
        fail=fail,
        n=len(hist) - 1,
        wall=round(dt, 1),
        hist=hist,
    )
    print(json.dumps(res), flush=True)
    return res


if __name__ == "__main__":
    g = sys.argv[1]
    seeds = [int(s) for s in sys.argv[2].split(",")]
    R = [episode(g, s) for s in seeds]
    f = [x["final"] for x in R]
    print(
        "SUMMARY",
        g,
        "mean",
        round(np.mean(f), 3),
        "min",
        min(f),
        ">=0.9:",
        sum(x >= 0.9 for x in f),
        "/",
        len(f),
        "fails",
        sum(bool(x["fail"]) for x in R),
        "wall",
        round(np.mean([x["wall"] for x in R]), 1),
    )
