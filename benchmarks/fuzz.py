"""The long fuzz run: N damaged inputs per surface through the code the commands run on them.

    python benchmarks/fuzz.py                     # 10,000 inputs per surface
    python benchmarks/fuzz.py --count 2000 --seed 3 --json out.json

Surfaces: plan text, YAML plans, task files, keypoints JSON, LLM replies (clasp_cli/testing/fuzz.py has
the seeds, the damage and the checks). For each: how many inputs were accepted, refused with located
errors, refused without a place (a defect), or escaped as an exception (a defect); inputs over 5 s
(a defect); the slowest input. Defects are printed with the input that caused them; exit code 1 if any.
"""

from __future__ import annotations

import argparse
import collections
import json
import platform
import sys
import time

from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from clasp_cli.testing.fuzz import SURFACES, fuzz_surface

SLOW = 5.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--count", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--surfaces", default=",".join(SURFACES))
    parser.add_argument("--json", default="")
    args = parser.parse_args()
    rows, defects = [], []
    with Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn(),
                  transient=True) as progress:  # fmt: skip
        for name in args.surfaces.split(","):
            bar = progress.add_task(name, total=args.count)
            counts: collections.Counter[str] = collections.Counter()
            slow, slowest, started = 0, 0.0, time.perf_counter()
            for text, outcome in fuzz_surface(name, args.count, args.seed, lambda b=bar: progress.advance(b)):
                counts[outcome.kind] += 1
                slowest = max(slowest, outcome.seconds)
                if outcome.seconds > SLOW:
                    slow += 1
                if outcome.defect or outcome.seconds > SLOW:
                    defects.append({"surface": name, "kind": outcome.kind, "detail": outcome.detail,
                                    "seconds": outcome.seconds, "input": text[:500]})  # fmt: skip
            rows.append({"surface": name, "inputs": args.count, **{k: counts[k] for k in
                         ("ok", "located", "unlocated", "crash")}, "over_5_s": slow, "slowest_s": slowest,
                         "wall_s": time.perf_counter() - started})  # fmt: skip
    print(f"machine: {platform.machine()}, Python {platform.python_version()}; seed {args.seed}")
    print("| surface | inputs | accepted | refused, located | refused, no place | exceptions | over 5 s "
          "| slowest (s) |")  # fmt: skip
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['surface']} | {r['inputs']} | {r['ok']} | {r['located']} | {r['unlocated']} "
              f"| {r['crash']} | {r['over_5_s']} | {r['slowest_s']:.3f} |")  # fmt: skip
    for d in defects[:20]:
        print(f"\n{d['surface']}: {d['kind']} ({d['seconds']:.2f} s): {d['detail']}")
        print(f"  input: {d['input'][:200]!r}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"rows": rows, "defects": defects}, f, indent=1)
    sys.exit(1 if defects else 0)


if __name__ == "__main__":
    main()
