"""Closed-loop bench records, summarised: success, cycles, wall time, failure kinds per garment, and how
well the loop's coverage estimate tracked the simulator's true coverage.

    python benchmarks/loop_report.py RESULTS.jsonl [MORE.jsonl ...] [--markdown]

With several files the records are pooled. The true coverage per cycle, and so the tracking, the cycles
after a flat one and the corrections' effect, is only in records made with `clasp bench --audit-coverage`;
so is `grasps` (where each two-handed grasp's ends lay against the true keypoints of the look it was
planned on, and what the cycle gained, for the first cycle and the later ones: "a lay edge" when the true
keypoints nearest its two ends form one of the garment's lay-out edges in either order, "off" when an end
lies more than 8 cm from every true keypoint; and by the belief, the lower of the ends' scores).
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
    return {
        "garments": rows,
        "total": total,
        "estimate_vs_true": tracking,
        "after_a_flat_cycle": _after_flat(records),
        "corrections": _corrections(records),
        "grasps": _grasps(records),
    }


NEAR = 0.08  # m: a grasped end this close to a true keypoint was grasped there


def grasp_kind(garment: str, ends: list[list[float]], truth: dict[str, list[float]]) -> str:
    """Whether two grasped ends held a lay-out edge of the garment, two other keypoints, or cloth off
    every keypoint (see the module's docstring)."""
    from clasp_cli.planning.embedded.layout import lay_edges

    nearest = []
    for x, y in ends:
        name, gap = min(((n, ((x - p[0]) ** 2 + (y - p[1]) ** 2) ** 0.5) for n, p in truth.items()),
                        key=lambda item: item[1])  # fmt: skip
        if gap > NEAR:
            return "off"
        nearest.append(name)
    edges = {frozenset(e) for e in lay_edges(garment)}
    return "a lay edge" if frozenset(nearest) in edges else "two other keypoints"


def _grasps(records: list[dict]) -> dict:
    rows: dict[tuple[str, str], list[float]] = defaultdict(list)
    for r in records:
        look = (r.get("loop") or {}).get("initial_audit")
        for c in r.get("cycles") or []:
            grasped, gain = c.get("grasped") or [], (c.get("measure") or {}).get("progress")
            if look and gain is not None and len(grasped) == 2 and all(n in look["seen_xy"] for n in grasped):
                when = "first" if c["cycle"] == 1 else "later"
                kind = grasp_kind(r["garment"], [look["seen_xy"][n] for n in grasped], look["true_xy"])
                scores = [look.get("score", {}).get(n) for n in grasped]
                rows[(when, kind)].append(gain)
                if None not in scores:
                    band = "belief >= 0.4" if min(scores) >= 0.4 else "belief < 0.4"
                    rows[(when, band)].append(gain)
            look = (c.get("observed") or {}).get("audit")
    return {
        f"{when}: {kind}": {
            "cycles": len(gains),
            "mean_gain": round(mean(gains), 3),
            "gained": round(sum(g > 0 for g in gains) / len(gains), 2),
        }
        for (when, kind), gains in sorted(rows.items())
    }


FLAT = 0.93  # true coverage from which a garment counts as laid out


def _audited_pairs(records: list[dict]):
    """(cycle, next cycle) pairs whose true coverages were both recorded."""
    for r in records:
        cycles = r.get("cycles") or []
        for a, b in zip(cycles, cycles[1:], strict=False):
            if a.get("true_coverage") is not None and b.get("true_coverage") is not None:
                yield a, b


def _after_flat(records: list[dict]) -> dict:
    """Cycles run after one that had reached FLAT true coverage, and how many lowered it."""
    pairs = [(a, b) for a, b in _audited_pairs(records) if a["true_coverage"] >= FLAT]
    return {"cycles": len(pairs), "lowered": sum(b["true_coverage"] < a["true_coverage"] for a, b in pairs)}


def _corrections(records: list[dict]) -> dict:
    """Correction cycles and how many raised the true coverage."""
    pairs = [(a, b) for a, b in _audited_pairs(records) if b["kind"] == "correction"]
    return {"cycles": len(pairs), "gained": sum(b["true_coverage"] > a["true_coverage"] for a, b in pairs)}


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
    parser.add_argument("records", nargs="+", help="results.jsonl of one or more bench runs")
    parser.add_argument("--markdown", action="store_true", help="print the per-garment table as Markdown")
    args = parser.parse_args()
    records = []
    for path in args.records:
        with open(path, encoding="utf-8") as handle:
            records += [json.loads(line) for line in handle if line.strip()]
    summary = summarise(records)
    print(markdown(summary) if args.markdown else json.dumps(summary, indent=2))


if __name__ == "__main__":
    main()
