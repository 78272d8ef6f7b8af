"""Keypoint detector latency per frame on this machine's CPU (not a test: timings vary with load).

    python benchmarks/detector_latency.py [--checkpoint PATH] [--threads 1] [--repeats 30]
    python benchmarks/detector_latency.py --compare REF [--repeats 30] [--check]

Times the parts of `Detector.detect` on a rendered T-shirt frame with sensor noise (one thread, batch
1): depth pre-processing (crop, RANSAC table plane, inpainting, mask), the network (encoder, heatmap
head, decoding), and the whole detect without and with the pose search (the frame as it lies and four
turns of it: five network passes in one batch; `Detector.load(pose_search=...)`, on by default), and
the look of an episode (`detect` given the camera, as the observers call it: the input at the training
scale and a flat garment named by its outline too) on that T-shirt and on a flat towel.

--compare REF: REF is another checkout of the project (`git worktree add /tmp/det-old <commit>`). The
same measurements run in two worker processes, one importing REF's clasp_cli and one this checkout's,
taking turns repeat by repeat (the order swapped every repeat) so that both meet the same machine load;
prints both sets of medians and their ratios. --check also compares the two checkouts' keypoints
(pixels, visibility, scores) and table planes on 48 rendered frames: four garments, variants 0-3, three
noise seeds, two of them turned (30 and 120 degrees) so that the pose search has work to do.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

# the last two: `detect` as an episode's observer calls it, with the camera, so that the input is at the
# training scale and a flat garment's outline names it (silhouette_names.py): a T-shirt (searched) and a
# towel (named by its fitted rectangle, not searched)
PARTS = ("preprocess", "network", "detect", "detect_pose_search", "episode_look_tshirt", "episode_look_towel")
ROOT = Path(__file__).resolve().parents[1]
GARMENTS = ("tshirt", "towel", "trousers", "skirt")


def frame(garment: str = "tshirt", variant: int = 4, seed: int = 0, turn_deg: float = 0.0) -> np.ndarray:
    """A garment lying flat on the table, rendered top-down, with sensor noise of `seed`."""
    from clasp_cli.garments.mesh import make_garment
    from clasp_cli.perception.dataset.noise import sensor_noise
    from clasp_cli.sim.camera import Camera
    from clasp_cli.sim.render import render_depth

    mesh = make_garment(garment, variant)
    vertices = mesh.vertices.copy()
    if turn_deg:
        a = np.radians(turn_deg)
        rotation = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
        vertices[:, :2] = vertices[:, :2] @ rotation.T
    vertices[:, 2] += 0.003
    depth = render_depth(Camera.top_down(), vertices, mesh.faces)
    return sensor_noise(depth, np.random.default_rng(seed)).astype(np.float32)


def check_frames() -> list[tuple[str, str, np.ndarray]]:
    return [
        (f"{g}/v{v}/s{s}", g, frame(g, v, s, (0.0, 30.0, 120.0)[s]))
        for g in GARMENTS
        for v in range(4)
        for s in range(3)
    ]


class Bench:
    """The measurements, in whatever checkout `clasp_cli` is imported from."""

    def __init__(self, checkpoint: str | None, threads: int):
        import cv2
        import torch

        from clasp_cli.perception.detector import Detector

        torch.set_num_threads(threads)
        cv2.setNumThreads(threads)
        self.plain = Detector.load(checkpoint, pose_search=False)
        self.search = Detector.load(checkpoint, pose_search=True)
        from clasp_cli.sim.camera import Camera

        self.camera = Camera.top_down()
        self.depth, self.towel = frame(), frame("towel")
        for _ in range(2):  # warm-up
            self.time_once()

    def time_once(self) -> dict[str, float]:
        import torch

        from clasp_cli.perception.inference import predict
        from clasp_cli.perception.preprocess import prepare_depth

        t0 = time.perf_counter()
        prepared = prepare_depth(self.depth, self.plain.config.image_size)
        t1 = time.perf_counter()
        predict(self.plain.model, torch.from_numpy(prepared.input)[None, None])
        t2 = time.perf_counter()
        self.plain.detect(self.depth, "tshirt")
        t3 = time.perf_counter()
        self.search.detect(self.depth, "tshirt")
        t4 = time.perf_counter()
        self.search.detect(self.depth, "tshirt", self.camera)
        t5 = time.perf_counter()
        self.search.detect(self.towel, "towel", self.camera)
        t6 = time.perf_counter()
        return dict(zip(PARTS, (t1 - t0, t2 - t1, t3 - t2, t4 - t3, t5 - t4, t6 - t5), strict=True))

    def outputs(self) -> list[dict]:
        from clasp_cli.perception.preprocess import (
            crop_to_square,
            fit_table_plane,
            table_depth,
            validate_depth,
        )

        rows = []
        for name, garment, depth in check_frames():
            crop, _ = crop_to_square(validate_depth(depth), self.plain.config.image_size)
            row = {"frame": name, "table_m": table_depth(fit_table_plane(crop), crop.shape).ravel().tolist()}
            for key, detector, category in (
                ("plain", self.plain, garment),
                ("search", self.search, garment),
                ("auto", self.plain, None),
            ):
                found = detector.detect(depth, category)
                row[key] = {
                    "garment": found.garment,
                    **{n: [k.u, k.v, k.visible, k.score] for n, k in found.keypoints.items()},
                }
            rows.append(row)
        return rows


def worker(args: argparse.Namespace) -> None:
    """Answers the parent's requests on stdin, one JSON line each on stdout."""
    import clasp_cli

    bench = Bench(args.checkpoint, args.threads)
    out = sys.stdout
    out.write(json.dumps({"ready": str(Path(clasp_cli.__file__).resolve().parents[1])}) + "\n")
    out.flush()
    for line in sys.stdin:
        request = line.strip()
        if request == "time":
            answer = bench.time_once()
        elif request == "check":
            answer = bench.outputs()
        else:
            break
        out.write(json.dumps(answer) + "\n")
        out.flush()


class Worker:
    def __init__(self, root: Path, args: argparse.Namespace):
        env = {**os.environ, "PYTHONPATH": str(root)}
        command = [sys.executable, str(Path(__file__).resolve()), "--worker", "--threads", str(args.threads)]
        if args.checkpoint:
            command += ["--checkpoint", args.checkpoint]
        self.proc = subprocess.Popen(
            command, cwd=root, env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True
        )
        self.root = self.ask(None)["ready"]
        if Path(self.root) != root.resolve():
            raise SystemExit(f"the worker for {root} imported clasp_cli from {self.root}")

    def ask(self, request: str | None):
        if request is not None:
            self.proc.stdin.write(request + "\n")
            self.proc.stdin.flush()
        line = self.proc.stdout.readline()
        if not line:
            raise SystemExit(f"the worker for {self.root if hasattr(self, 'root') else '?'} died")
        return json.loads(line)

    def close(self) -> None:
        self.proc.stdin.close()
        self.proc.wait(timeout=60)


def commit_of(root: Path) -> str:
    try:
        return subprocess.run(
            ["git", "-C", str(root), "rev-parse", "--short", "HEAD"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "?"


def medians(times: list[dict[str, float]]) -> dict[str, float]:
    return {p: round(1000 * statistics.median(t[p] for t in times), 2) for p in PARTS}


def compare_outputs(ref: list[dict], new: list[dict]) -> dict:
    worst_px, worst_score, worst_table, flips, renamed, where = 0.0, 0.0, 0.0, 0, 0, None
    for a, b in zip(ref, new, strict=True):
        worst_table = max(worst_table, float(np.abs(np.subtract(a["table_m"], b["table_m"])).max()))
        for key in ("plain", "search", "auto"):
            ka, kb = dict(a[key]), dict(b[key])
            if ka.pop("garment") != kb.pop("garment") or ka.keys() != kb.keys():
                renamed += 1
                continue
            for name, (u, v, visible, score) in ka.items():
                u2, v2, visible2, score2 = kb[name]
                if max(abs(u - u2), abs(v - v2)) > worst_px:
                    worst_px, where = max(abs(u - u2), abs(v - v2)), f"{a['frame']} {key} {name}"
                worst_score = max(worst_score, abs(score - score2))
                flips += visible != visible2
    return {
        "frames": len(new),
        "max_keypoint_diff_px": worst_px,
        "max_keypoint_diff_at": where,
        "max_score_diff": worst_score,
        "visibility_flips": flips,
        "garment_or_names_differ": renamed,
        "max_table_depth_diff_m": worst_table,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--checkpoint", default=None)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--repeats", type=int, default=30)
    parser.add_argument(
        "--compare", metavar="REF", type=Path, default=None, help="another checkout to time against"
    )
    parser.add_argument(
        "--check", action="store_true", help="with --compare: compare keypoints and planes too"
    )
    parser.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        worker(args)
        return

    load_before = os.getloadavg()
    if args.compare is None:
        sys.path.insert(0, str(ROOT))
        bench = Bench(args.checkpoint, args.threads)
        times = [bench.time_once() for _ in range(args.repeats)]
        result = {
            "threads": args.threads,
            "repeats": args.repeats,
            **{f"{p}_ms_median": v for p, v in medians(times).items()},
            "detect_ms_p90": round(1000 * float(np.percentile([t["detect"] for t in times], 90)), 2),
            "parameters_millions": round(sum(p.numel() for p in bench.plain.model.parameters()) / 1e6, 2),
            "load_average": [round(x, 2) for x in (*load_before, *os.getloadavg())],
        }
        print(json.dumps(result, indent=2))
        return

    workers = {"ref": Worker(args.compare, args), "new": Worker(ROOT, args)}
    times: dict[str, list[dict[str, float]]] = {"ref": [], "new": []}
    for i in range(args.repeats):
        for key in ("ref", "new") if i % 2 == 0 else ("new", "ref"):
            times[key].append(workers[key].ask("time"))
    ref, new = medians(times["ref"]), medians(times["new"])
    paired = {
        p: round(statistics.median(a[p] / b[p] for a, b in zip(times["ref"], times["new"], strict=True)), 3)
        for p in PARTS
    }
    result = {
        "threads": args.threads,
        "repeats": args.repeats,
        "ref": {
            "checkout": str(args.compare),
            "commit": commit_of(args.compare),
            **{f"{p}_ms_median": v for p, v in ref.items()},
        },
        "new": {
            "checkout": str(ROOT),
            "commit": commit_of(ROOT),
            **{f"{p}_ms_median": v for p, v in new.items()},
        },
        "ratio_of_medians": {p: round(ref[p] / new[p], 3) for p in PARTS},
        "median_of_paired_ratios": paired,
        "load_average_1_5_15_before_after": [round(x, 2) for x in (*load_before, *os.getloadavg())],
    }
    if args.check:
        result["outputs"] = compare_outputs(workers["ref"].ask("check"), workers["new"].ask("check"))
    for w in workers.values():
        w.close()
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
