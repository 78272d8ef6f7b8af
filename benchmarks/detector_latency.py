"""Keypoint detector latency per frame on this machine's CPU (not a test: timings vary with load).

    python benchmarks/detector_latency.py [--checkpoint PATH] [--threads 1] [--repeats 30]

Times the two parts of `Detector.detect` separately: depth pre-processing (crop, RANSAC table plane,
inpainting, mask) and the network (encoder + heatmap head + decoding), on a rendered garment frame.
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np


def frame() -> np.ndarray:
    from clasp_cli.garments.mesh import make_garment
    from clasp_cli.perception.dataset.noise import sensor_noise
    from clasp_cli.sim.camera import Camera
    from clasp_cli.sim.render import render_depth

    mesh = make_garment("tshirt", 4)
    vertices = mesh.vertices.copy()
    vertices[:, 2] += 0.003
    depth = render_depth(Camera.top_down(), vertices, mesh.faces)
    return sensor_noise(depth, np.random.default_rng(0)).astype(np.float32)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--checkpoint", default=None)
    parser.add_argument("--threads", type=int, default=1)
    parser.add_argument("--repeats", type=int, default=30)
    args = parser.parse_args()

    import cv2
    import torch

    from clasp_cli.perception.detector import Detector
    from clasp_cli.perception.inference import predict
    from clasp_cli.perception.preprocess import prepare_depth

    torch.set_num_threads(args.threads)
    cv2.setNumThreads(args.threads)
    detector = Detector.load(args.checkpoint)
    depth = frame()
    detector.detect(depth, "tshirt")  # warm-up
    pre, net, total = [], [], []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        prepared = prepare_depth(depth, detector.config.image_size)
        t1 = time.perf_counter()
        predict(detector.model, torch.from_numpy(prepared.input)[None, None])
        t2 = time.perf_counter()
        detector.detect(depth, "tshirt")
        t3 = time.perf_counter()
        pre.append(t1 - t0)
        net.append(t2 - t1)
        total.append(t3 - t2)
    result = {
        "threads": args.threads,
        "repeats": args.repeats,
        "preprocess_ms_median": round(1000 * statistics.median(pre), 2),
        "network_ms_median": round(1000 * statistics.median(net), 2),
        "detect_ms_median": round(1000 * statistics.median(total), 2),
        "detect_ms_p90": round(1000 * float(np.percentile(total, 90)), 2),
        "parameters_millions": round(sum(p.numel() for p in detector.model.parameters()) / 1e6, 2),
    }
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
