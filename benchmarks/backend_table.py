"""Two benches of the same tasks and seeds on two physics backends, side by side.

    python benchmarks/backend_table.py PYBULLET.jsonl MUJOCO.jsonl [--names pybullet,mujoco]
    python benchmarks/backend_table.py --table-ii PYBULLET-summary.json MUJOCO-summary.json

Per family and per task: successes of each, the difference in points (second minus first), mean episode
wall time of each and their ratio (first over second: how many times faster the second ran), and how many
episodes each lost to a failed stability guard. Only (task, trial) pairs present in both files count, so
a half-finished bench compares on what it has.
"""

from __future__ import annotations

import argparse
import json
from collections import defaultdict


def load(path: str) -> dict[tuple[str, int], dict]:
    with open(path, encoding="utf-8") as handle:
        return {(r["task"], r["trial"]): r for r in map(json.loads, filter(str.strip, handle))}


def unstable(record: dict) -> bool:
    reason = record.get("reason", "")
    return any(
        word in reason for word in ("exploded", "went through the table", "simulation failed", "unstable")
    )


def rows(a: dict, b: dict, key) -> list[tuple]:
    groups: dict[str, list] = defaultdict(list)
    for k in sorted(set(a) & set(b)):
        groups[key(k[0])].append(k)
    out = []
    for name, keys in sorted(groups.items()):
        n = len(keys)
        sa, sb = sum(a[k]["success"] for k in keys), sum(b[k]["success"] for k in keys)
        wa, wb = sum(a[k]["wall_time"] for k in keys) / n, sum(b[k]["wall_time"] for k in keys) / n
        ua, ub = sum(unstable(a[k]) for k in keys), sum(unstable(b[k]) for k in keys)
        out.append((name, n, sa, sb, 100.0 * (sb - sa) / n, wa, wb, wa / wb if wb else float("nan"), ua, ub))
    return out


def table(title: str, data: list[tuple], first: str, second: str) -> str:
    head = (
        f"| {title} | trials | {first} | {second} | difference (points) | {first} wall s | {second} wall s "
        f"| {second} faster | guard failures {first} / {second} |"
    )
    lines = [head, "|" + "---|" * 9]
    for name, n, sa, sb, diff, wa, wb, ratio, ua, ub in data:
        lines.append(
            f"| {name} | {n} | {sa} ({100 * sa / n:.0f}%) | {sb} ({100 * sb / n:.0f}%) | {diff:+.0f} "
            f"| {wa:.1f} | {wb:.1f} | {ratio:.2f}x | {ua} / {ub} |"
        )
    return "\n".join(lines)


def table_ii(first_summary: str, second_summary: str, first: str, second: str) -> str:
    """Table II with both backends' columns, from two bench folders' summary.json files. Where the two
    ran different numbers of trials (a 120-trial run beside a 10-trial one), each column says its own."""
    from clasp_cli.bench.report import GROUP_TITLES, label

    a, b = (json.load(open(path, encoding="utf-8"))["table_ii"] for path in (first_summary, second_summary))
    twins = {group: {c["name"]: c for c in b.get(group, [])} for group in a}
    per_column = any(
        cell["trials"] != twins[group][cell["name"]]["trials"] for group, cells in a.items() for cell in cells
    )
    if per_column:
        lines = [
            f"| group | task | {first} (%) | 95% CI | trials | {second} (%) | 95% CI | trials "
            "| paper CLASP (%) |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
    else:
        lines = [
            f"| group | task | {first} (%) | 95% CI | {second} (%) | 95% CI | trials | paper CLASP (%) |",
            "|---|---|---|---|---|---|---|---|",
        ]
    for group, cells in a.items():
        for cell in cells:
            twin = twins[group][cell["name"]]
            if not cell["trials"] and not twin["trials"]:
                continue  # a task neither bench ran (e.g. flattening in a fold/hang/place run)
            cols = []
            for c in (cell, twin):
                low, high = c["ci95"]
                cols += [f"{100 * c['rate']:.0f}", f"{100 * low:.0f}-{100 * high:.0f}"]
                if per_column:
                    cols.append(str(c["trials"]))
            paper = "-" if cell["paper"] is None else f"{cell['paper']:.1f}"
            trials = "" if per_column else f" {cell['trials']} |"
            lines.append(
                f"| {GROUP_TITLES[group]} | {label(cell['name'])} | {' | '.join(cols)} |{trials} {paper} |"
            )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("first")
    parser.add_argument("second")
    parser.add_argument(
        "--names", default="pybullet,mujoco", help="what to call the two (default: %(default)s)"
    )
    parser.add_argument(
        "--table-ii", action="store_true",
        help="instead: Table II with both columns; FIRST and SECOND are the benches' summary.json",
    )  # fmt: skip
    args = parser.parse_args()
    if args.table_ii:
        print(table_ii(args.first, args.second, *args.names.split(",")))
        return
    a, b = load(args.first), load(args.second)
    first, second = args.names.split(",")
    everything = rows(a, b, lambda task: "all")
    print(table("family", rows(a, b, lambda task: task.split("-")[0]) + everything, first, second))
    print()
    print(table("task", rows(a, b, lambda task: task), first, second))


if __name__ == "__main__":
    main()
