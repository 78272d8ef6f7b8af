"""Closed-loop bench records, summarised: success, cycles, wall time, failure kinds per garment, and how
well the loop's coverage estimate tracked the simulator's true coverage.

    python benchmarks/loop_report.py results/flatten-closed/results.jsonl [--markdown]

The true coverage per cycle is only in records made with `clasp bench --audit-coverage`.
"""

from __future__ import annotations

import argparse
import json
import re
from collections import Counter, defaultdict
from statistics import mean


def failure_kind(record: dict) -> str:
    if record.get("success"):
        return "success"
    reason = record.get("reason", "")
    if "simulation failed" in reason or "simulation has failed" in reason:
        where = re.search(r"during ([a-z -]+?):", reason)
        return f"simulation failed ({where.group(1)})" if where else "simulation failed"
    if reason.startswith("not flat enough"):
        return "not flat enough"
    return reason.split(":")[0][:60]


def summarise(records: list[dict]) -> dict:
    by_garment: dict[str, list[dict]] = defaultdict(list)
    for r in records:
        by_garment[r["garment"]].append(r)
    rows = {}
    for garment, rs in sorted(by_garment.items()):
        rows[garment] = {
            "trials": len(rs),
            "successes": sum(bool(r["success"]) for r in rs),
            "cycles_mean": round(mean(len(r.get("cycles") or []) for r in rs), 2),
            "wall_s_mean": round(mean(r["wall_time"] for r in rs), 1),
            "failures": dict(Counter(failure_kind(r) for r in rs if not r["success"])),
        }
    pairs = [
        (c["measure"]["coverage"], c["true_coverage"])
        for r in records
        for c in r.get("cycles") or []
        if c.get("measure") and c.get("true_coverage") is not None
    ]
    tracking = {}
    if pairs:
        errors = [est - true for est, true in pairs]
        tracking = {
            "cycles": len(pairs),
            "mean_error": round(mean(errors), 3),
            "mean_abs_error": round(mean(abs(e) for e in errors), 3),
            "within_0.1": round(sum(abs(e) <= 0.1 for e in errors) / len(errors), 3),
        }
    total = {"trials": len(records), "successes": sum(bool(r["success"]) for r in records)}
    return {"garments": rows, "total": total, "estimate_vs_true": tracking}


def markdown(summary: dict) -> str:
    lines = [
        "| garment | success | cycles / episode | wall s / episode | failures |",
        "|---|---|---|---|---|",
    ]
    for garment, row in summary["garments"].items():
        fails = ", ".join(f"{k} {v}" for k, v in sorted(row["failures"].items())) or "-"
        lines.append(
            f"| {garment} | {row['successes']}/{row['trials']} | {row['cycles_mean']} | "
            f"{row['wall_s_mean']} | {fails} |"
        )
    t = summary["total"]
    lines.append(f"| all | {t['successes']}/{t['trials']} | | | |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("records", help="results.jsonl of a bench run")
    parser.add_argument("--markdown", action="store_true", help="print the per-garment table as Markdown")
    args = parser.parse_args()
    with open(args.records, encoding="utf-8") as handle:
        records = [json.loads(line) for line in handle if line.strip()]
    summary = summarise(records)
    print(markdown(summary) if args.markdown else json.dumps(summary, indent=2))


if __name__ == "__main__":
    main()
