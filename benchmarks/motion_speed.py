"""Time TOPP-RA parameterisation of typical primitive paths (3-8 waypoints), per arm and per step.

    python benchmarks/motion_speed.py [--repeats 20] [--seed 0]

Prints a markdown table (median and 90th percentile wall time per call) for docs/motion.md.
"""

from __future__ import annotations

import argparse
import platform
import statistics
import time

import numpy as np


def primitive_paths(rng: np.random.Generator) -> dict[str, np.ndarray]:
    """Waypoint sets shaped like the primitives': approach/descend/lift, carry, press, fold arcs."""
    grasp = rng.uniform([-0.3, -0.3, 0.0], [0.3, 0.3, 0.0])
    place = rng.uniform([-0.3, -0.3, 0.0], [0.3, 0.3, 0.0])
    up, low = np.array([0, 0, 0.12]), np.array([0, 0, 0.01])
    mid = 0.5 * (grasp + place) + [0, 0, 0.2]
    return {
        "grasp (3)": np.stack([grasp + up, grasp + low, grasp + up]),
        "press (3)": np.stack([grasp + up, grasp + [0, 0, -0.01], grasp + up]),
        "moveto (4)": np.stack([grasp + low, grasp + up, place + up, place + low]),
        "fold (6)": np.stack([grasp + up, grasp + low, grasp + up, mid, place + up, place + low]),
        "fold+retreat (8)": np.stack(
            [grasp + up, grasp + low, grasp + up, mid, place + up, place + low, place + up, place + 2 * up]
        ),
    }


def timed(fn, repeats: int) -> tuple[float, float]:
    samples = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - t0)
    samples.sort()
    return statistics.median(samples) * 1e3, samples[int(0.9 * (len(samples) - 1))] * 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=20)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    t0 = time.perf_counter()
    from clasp_cli.motion import MotionLimits, make_path, plan_step, time_parameterize

    import_s = time.perf_counter() - t0
    rng = np.random.default_rng(args.seed)
    paths = primitive_paths(rng)
    limits = MotionLimits()
    dt = 1 / 240
    time_parameterize(make_path(paths["grasp (3)"]), limits)  # warm caches before timing

    print(
        f"machine: {platform.machine()}, {platform.processor() or 'cpu'}, python {platform.python_version()}"
    )
    print(f"import clasp_cli.motion (with toppra): {import_s:.2f} s\n")
    print("| path (waypoints) | mode | duration s | deviation mm | time_parameterize ms (median / p90) |")
    print("|---|---|---|---|---|")
    for name, wp in paths.items():
        for mode, densify in (("linear", None), ("spline", None), ("spline", 0.02)):
            path = make_path(wp, mode, densify)
            traj = time_parameterize(path, limits)
            med, p90 = timed(lambda path=path: time_parameterize(path, limits), args.repeats)
            label = mode if densify is None else f"spline, densify {densify}"
            print(
                f"| {name} | {label} | {traj.duration:.2f} | {path.max_deviation() * 1e3:.1f} "
                f"| {med:.1f} / {p90:.1f} |"
            )
    left, right = paths["fold (6)"], paths["fold (6)"] + [0.3, 0, 0]
    med, p90 = timed(lambda: plan_step({"left": left, "right": right}, dt, limits), args.repeats)
    print(f"\nplan_step, two arms x 6 waypoints, linear, sampled at 240 Hz: {med:.1f} / {p90:.1f} ms")


if __name__ == "__main__":
    main()
