"""Two bench record files, trial by trial: which (task, trial) pairs ended with the same metric values.

    python benchmarks/compare_records.py BEFORE.jsonl AFTER.jsonl

Only pairs present in both files (same task and trial index, hence the same seed and garment) are
compared. Exit code 0 when every compared pair is identical, 1 otherwise.
"""

from __future__ import annotations

import argparse
import json
import sys


def load(path: str) -> dict[tuple[str, int], dict]:
    with open(path, encoding="utf-8") as handle:
        return {(r["task"], r["trial"]): r for r in map(json.loads, filter(str.strip, handle))}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("before")
    parser.add_argument("after")
    args = parser.parse_args()
    before, after = load(args.before), load(args.after)
    keys = sorted(set(before) & set(after))
    changed = []
    for key in keys:
        a, b = before[key], after[key]
        if a["seed"] != b["seed"] or a["metric"] != b["metric"] or a["success"] != b["success"]:
            changed.append(key)
    wins = sum(bool(after[k]["success"]) for k in keys), sum(bool(before[k]["success"]) for k in keys)
    print(
        f"{len(keys)} pairs compared, {len(keys) - len(changed)} identical; successes {wins[1]} -> {wins[0]}"
    )
    for task, trial in changed:
        was, now = before[(task, trial)]["reason"], after[(task, trial)]["reason"]
        print(f"  changed: {task} #{trial}: {was!r} -> {now!r}")
    sys.exit(1 if changed else 0)


if __name__ == "__main__":
    main()
