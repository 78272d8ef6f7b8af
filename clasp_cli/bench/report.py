"""Summaries of bench records: success rates with 95% Wilson intervals, laid out like the paper's Table II."""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from pathlib import Path

from clasp_cli.garments.ontology import CARDS

FAMILY_NAMES = {"flatten": "Flattening", "hang": "Hanging", "place": "Placing", "fold": "Folding"}
GROUP_TITLES = {
    "unseen_object": "unseen object",
    "unseen_requirement": "unseen requirement (folding)",
    "seen_object": "seen object",
    "beyond_paper": "beyond the paper",
}
GARMENT_NAMES = {name: card.display_name for name, card in CARDS.items()}


def wilson_interval(successes: int, n: int, z: float = 1.959964) -> tuple[float, float]:
    """95% Wilson score interval for a binomial proportion (sane at 0 and n, unlike the normal one)."""
    if n == 0:
        return (0.0, 1.0)
    p = successes / n
    denom = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    low, high = max(0.0, centre - half), min(1.0, centre + half)
    # At 0 or n successes the bound is exactly 0 or 1; floating point would leave 1e-16 off it.
    return (0.0 if successes == 0 else low, 1.0 if successes == n else high)


@dataclass
class Cell:
    name: str
    successes: int
    trials: int
    paper: float | None  # the paper's CLASP success rate (%), measured on SoftGym; None: not in its table

    @property
    def rate(self) -> float:
        return self.successes / self.trials if self.trials else float("nan")

    def to_dict(self) -> dict:
        low, high = wilson_interval(self.successes, self.trials)
        return {
            "name": self.name,
            "successes": self.successes,
            "trials": self.trials,
            "rate": None if not self.trials else round(self.rate, 4),
            "ci95": [round(low, 4), round(high, 4)],
            "paper": self.paper,
        }


def paper_numbers() -> dict:
    return json.loads((Path(__file__).parent / "paper_table2.json").read_text())


def per_task(records: list[dict]) -> dict[str, tuple[int, int]]:
    out: dict[str, tuple[int, int]] = {}
    for r in records:
        s, n = out.get(r["task"], (0, 0))
        out[r["task"]] = (s + bool(r.get("success")), n + 1)
    return out


def table_ii(records: list[dict], requirements: dict[str, str]) -> dict[str, list[Cell]]:
    """The paper's groups: unseen object, unseen requirement (position/direction/times), seen object.

    `requirements` maps unseen-requirement task ids to their requirement; their trials pool per requirement.
    Tasks the paper's table has no cell for (garments it did not try, the storage folds) follow, one cell
    each, as "beyond the paper", when the records hold any.
    """
    paper = paper_numbers()
    counts = per_task(records)
    groups: dict[str, list[Cell]] = {}
    for group in ("unseen_object", "seen_object"):
        groups[group] = [Cell(task, *counts.get(task, (0, 0)), paper[group][task]) for task in paper[group]]
    pooled = []
    for req, value in paper["unseen_requirement"].items():
        tasks = [t for t, r in requirements.items() if r == req]
        s = sum(counts.get(t, (0, 0))[0] for t in tasks)
        n = sum(counts.get(t, (0, 0))[1] for t in tasks)
        pooled.append(Cell(req, s, n, value))
    groups["unseen_requirement"] = pooled
    covered = set(paper["unseen_object"]) | set(paper["seen_object"]) | set(requirements)
    beyond = [Cell(task, s, n, None) for task, (s, n) in sorted(counts.items()) if task not in covered]
    if beyond:
        groups["beyond_paper"] = beyond
    return groups


def label(cell_name: str) -> str:
    if "-" not in cell_name:
        return cell_name.capitalize()
    family, garment, *suffix = cell_name.split("-")
    base = f"{FAMILY_NAMES[family]} {GARMENT_NAMES[garment]}"
    return f"{base} ({' '.join(suffix)})" if suffix else base  # "Folding Trousers (storage)"


def summary(records: list[dict], requirements: dict[str, str]) -> dict:
    groups = table_ii(records, requirements)
    counts = per_task(records)
    walls = [r["wall_time"] for r in records if "wall_time" in r]
    reasons: dict[str, int] = {}
    for r in records:
        if not r.get("success"):
            # Numbers differ trial to trial; the kind of failure is what a reader wants counted.
            reason = re.sub(r"-?\d+(\.\d+)?", "#", r.get("reason") or "")
            key = (r.get("stage") or "?") + ": " + reason[:70]
            reasons[key] = reasons.get(key, 0) + 1
    return {
        "trials": len(records),
        "successes": sum(bool(r.get("success")) for r in records),
        "mean_episode_wall_time_s": round(sum(walls) / len(walls), 3) if walls else None,
        "table_ii": {g: [c.to_dict() for c in cells] for g, cells in groups.items()},
        "per_task": {
            t: {"successes": s, "trials": n, "ci95": [round(x, 4) for x in wilson_interval(s, n)]}
            for t, (s, n) in sorted(counts.items())
        },
        "failure_reasons": dict(sorted(reasons.items(), key=lambda kv: -kv[1])[:15]),
        "note": "paper numbers: CLASP on SoftGym (FleX), a different simulator; ours: PyBullet cloth",
    }


def markdown_table(summ: dict) -> str:
    """Table II as Markdown: ours (95% CI) beside the paper's CLASP number."""
    lines = ["| group | task | ours (%) | 95% CI | trials | paper CLASP (%) |", "|---|---|---|---|---|---|"]
    for group, cells in summ["table_ii"].items():
        for cell in cells:
            rate = "n/a" if cell["rate"] is None else f"{100 * cell['rate']:.1f}"
            low, high = cell["ci95"]
            paper = "-" if cell["paper"] is None else f"{cell['paper']:.1f}"
            title = GROUP_TITLES[group]
            lines.append(
                f"| {title} | {label(cell['name'])} | {rate} | {100 * low:.0f}-{100 * high:.0f} | "
                f"{cell['trials']} | {paper} |"
            )
    return "\n".join(lines)


def plot(summ: dict, path: Path) -> None:
    """Table II as grouped bars: ours with 95% intervals beside the paper's, the three groups apart and
    titled, a 0% result drawn as a mark on the axis (a bar of height 0 would not show), the legend outside."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    titles = {**GROUP_TITLES, "unseen_requirement": "unseen requirement"}
    groups = [(g, [c for c in cells]) for g, cells in summ["table_ii"].items() if cells]
    xs, cells, spans, position = [], [], [], 0.0
    for _, group in groups:  # a gap of one bar width between groups
        start = position
        for cell in group:
            xs.append(position)
            cells.append(cell)
            position += 1.0
        spans.append((start, position - 1.0))
        position += 1.0
    x = np.array(xs)
    names = [label(c["name"]) for c in cells]
    ours = np.array([100 * (c["rate"] or 0.0) for c in cells])
    err = np.array(
        [[100 * ((c["rate"] or 0) - c["ci95"][0]), 100 * (c["ci95"][1] - (c["rate"] or 0))] for c in cells]
    ).T
    paper = np.array([np.nan if c["paper"] is None else c["paper"] for c in cells])
    backend = (summ.get("config") or {}).get("backend", "pybullet")
    engine = {"pybullet": "PyBullet", "mujoco": "MuJoCo"}.get(backend, backend)
    fig, ax = plt.subplots(figsize=(12, 5), dpi=110)
    ax.bar(x - 0.2, ours, 0.4, yerr=err, capsize=2, label=f"CLASP (this implementation, {engine})")
    ax.bar(x + 0.2, paper, 0.4, label="CLASP paper (SoftGym, different simulator)", alpha=0.6)
    zero = [i for i, c in enumerate(cells) if c["rate"] == 0.0]
    if zero:
        ax.plot(x[zero] - 0.2, np.full(len(zero), 1.0), "v", color="C0", markersize=6, label="0%")
    for (start, end), (group, _) in zip(spans, groups, strict=True):
        ax.text((start + end) / 2, 103, titles.get(group, group), ha="center", va="bottom", fontsize=9)
        if start > 0:
            ax.axvline(start - 1.0, color="0.7", linewidth=0.8)
    ax.set_xticks(x, names, rotation=60, ha="right", fontsize=8)
    ax.set_ylabel("success rate (%)")
    ax.set_ylim(0, 112)
    ax.set_xlim(x.min() - 0.8, x.max() + 0.8)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    ax.set_title(f"Table II analogue ({summ['trials']} trials)")
    fig.tight_layout()
    import io

    from clasp_cli.io_utils import write_bytes_atomic

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    plt.close(fig)
    write_bytes_atomic(path, buffer.getvalue())
