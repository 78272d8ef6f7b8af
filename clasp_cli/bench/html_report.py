"""A bench folder as one self-contained HTML page a person can open: `clasp report DIR`, `bench --report`.

The page holds the Table II analogue with 95% intervals beside the paper's numbers, the per-task table,
the failure kinds, and one row per trial: its before/after thumbnail (when the bench recorded them, in
DIR/thumbs/), metric, reason and the `clasp run` command that replays it. Everything is inline (CSS,
the small script that filters the trials, images as data URIs), so the file can be mailed or archived.
Every text from a record is HTML-escaped: a reason or plan is data, never markup.
"""

from __future__ import annotations

import base64
import html
from pathlib import Path
from typing import Any

from clasp_cli.bench.report import GROUP_TITLES, label, summary

THUMBS = "thumbs"  # DIR/thumbs/<task>-<trial>.png, written by the trials when the bench makes a report

_STYLE = """
body{font:14px/1.45 system-ui,-apple-system,Segoe UI,Roboto,sans-serif;margin:24px;color:#1b1f24;
max-width:1400px}
h1{font-size:22px;margin:0 0 4px} h2{font-size:17px;margin:28px 0 8px}
.meta{color:#57606a;margin-bottom:16px} code{font:12px ui-monospace,Menlo,Consolas,monospace}
table{border-collapse:collapse;margin:6px 0 12px} th,td{border-bottom:1px solid #d0d7de;padding:4px 8px;
text-align:left;vertical-align:top} th{background:#f6f8fa;position:sticky;top:0} td.num{text-align:right}
.ok{color:#1a7f37;font-weight:600} .bad{color:#cf222e;font-weight:600} .group{color:#57606a}
.bar{display:inline-block;height:10px;background:#2f81f7;vertical-align:middle}
.paper{display:inline-block;height:10px;background:#d29922;opacity:.6;vertical-align:middle}
img.thumb{image-rendering:pixelated;border:1px solid #d0d7de} .controls{margin:8px 0}
td.reason{max-width:420px} td.cmd code{white-space:nowrap}
"""

_SCRIPT = """
window.addEventListener('error', function(){
  var b=document.body; b.dataset.errors=(+b.dataset.errors||0)+1;
});
function filterTrials(){
  var onlyFailed=document.getElementById('only-failed').checked;
  var task=document.getElementById('task-filter').value;
  var shown=0;
  document.querySelectorAll('#trials tbody tr').forEach(function(row){
    var keep=(!onlyFailed||row.dataset.success==='false')&&(task===''||row.dataset.task===task);
    row.style.display=keep?'':'none'; if(keep){shown++;}
  });
  document.getElementById('shown').textContent=shown;
}
document.addEventListener('DOMContentLoaded', function(){
  document.getElementById('only-failed').addEventListener('change', filterTrials);
  document.getElementById('task-filter').addEventListener('change', filterTrials);
  filterTrials();
  document.body.dataset.ready='1';
});
"""


def replay_command(record: dict) -> str:
    """The `clasp run` command that plays this trial again (same task, seed, instance and settings)."""
    config = record.get("config") or {}
    parts = ["clasp run", "--task", record["task"], "--seed", str(record["seed"])]
    if record.get("variant") is not None:
        parts += ["--variant", str(record["variant"])]
    parts += ["--keypoints", str(config.get("keypoints", "oracle"))]
    if config.get("backend") and config["backend"] != "pybullet":
        parts += ["--backend", str(config["backend"])]
    if config.get("open_loop"):
        parts.append("--open-loop")
    if config.get("initial_state"):
        parts += ["--initial-state", str(config["initial_state"])]
    if config.get("max_cycles"):
        parts += ["--max-cycles", str(config["max_cycles"])]
    if config.get("resolution"):
        parts += ["--resolution", f"{100 * float(config['resolution']):g}"]
    if config.get("planner") and config["planner"] != "embedded":
        parts += ["--planner", str(config["planner"])]
    return " ".join(parts)


def thumbnail_name(task: str, trial: int) -> str:
    return f"{task}-{trial:04d}.png"


def _image(path: Path, alt: str) -> str:
    if not path.is_file():
        return '<span class="group">no picture</span>'
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f'<img class="thumb" src="data:image/png;base64,{data}" alt="{html.escape(alt)}">'


def _metric_text(metric: dict[str, Any]) -> str:
    items = []
    for key, value in (metric or {}).items():
        items.append(f"{key} {value:.3g}" if isinstance(value, int | float) else f"{key} {value}")
    return ", ".join(items[:4])


def render_report(records: list[dict], requirements: dict[str, str], folder: Path) -> str:
    """The page for these records (the bench folder `folder` holds the thumbnails, if any)."""
    e = html.escape
    summ = summary(records, requirements)
    config = records[0].get("config", {}) if records else {}
    versions = (records[-1].get("provenance") or records[-1].get("versions") or {}) if records else {}
    engine = {"pybullet": "PyBullet", "mujoco": "MuJoCo"}.get(config.get("backend", "pybullet"), "?")
    out: list[str] = [
        "<!doctype html><html lang=en><head><meta charset=utf-8>",
        "<meta name=viewport content='width=device-width,initial-scale=1'>",
        f"<title>CLASP bench report: {e(folder.name)}</title><style>{_STYLE}</style>",
        f"<script>{_SCRIPT}</script></head><body data-errors=0>",
        f"<h1>CLASP bench report: {e(folder.name)}</h1>",
        f"<div class=meta>{summ['trials']} trials, {summ['successes']} successes; engine {e(engine)}; "
        f"keypoints {e(str(config.get('keypoints', '?')))}; planner {e(str(config.get('planner', '?')))}; "
        f"{'open' if config.get('open_loop') else 'closed'} loop; commit "
        f"<code>{e(str(versions.get('commit') or '?'))[:12]}</code>. The paper's numbers were measured on "
        "SoftGym, a different simulator.</div>",
        "<h2>Table II analogue</h2>",
        "<div class=meta><span class=bar style='width:24px'></span> this implementation &nbsp; "
        "<span class=paper style='width:24px'></span> the paper's CLASP (SoftGym)</div>",
        "<table id=table-ii><thead><tr><th>group</th><th>task</th><th>ours</th><th>95% CI</th>"
        "<th>trials</th><th>paper CLASP</th><th></th></tr></thead><tbody>",
    ]
    for group, cells in summ["table_ii"].items():
        for cell in cells:
            rate = cell["rate"]
            ours = "n/a" if rate is None else f"{100 * rate:.1f}%"
            low, high = cell["ci95"]
            paper = "-" if cell["paper"] is None else f"{cell['paper']:.1f}%"
            bars = (
                f'<span class=bar style="width:{int(100 * (rate or 0))}px"></span><br>'
                f'<span class=paper style="width:{int(cell["paper"] or 0)}px"></span>'
            )
            title = GROUP_TITLES.get(group, group)
            out.append(
                f"<tr><td class=group>{e(title)}</td><td>{e(label(cell['name']))}</td>"
                f"<td class=num>{ours}</td><td class=num>{100 * low:.0f}-{100 * high:.0f}%</td>"
                f"<td class=num>{cell['trials']}</td><td class=num>{paper}</td>"
                f"<td>{bars}</td></tr>"
            )
    out.append("</tbody></table>")
    plot = folder / "table_ii.png"
    if plot.is_file():
        out.append(_image(plot, "Table II analogue as bars").replace('class="thumb"', "width=900"))
    out.append("<h2>Per task</h2><table id=per-task><thead><tr><th>task</th><th>successes</th>"
               "<th>95% CI</th></tr></thead><tbody>")  # fmt: skip
    for task, row in summ["per_task"].items():
        low, high = row["ci95"]
        out.append(
            f"<tr><td>{e(task)}</td><td class=num>{row['successes']}/{row['trials']}</td>"
            f"<td class=num>{100 * low:.0f}-{100 * high:.0f}%</td></tr>"
        )
    out.append("</tbody></table><h2>Failure kinds</h2>")
    if summ["failure_reasons"]:
        out.append("<table id=failures><thead><tr><th>trials</th><th>stage: reason</th></tr></thead><tbody>")
        for reason, count in summ["failure_reasons"].items():
            out.append(f"<tr><td class=num>{count}</td><td>{e(reason)}</td></tr>")
        out.append("</tbody></table>")
    else:
        out.append("<p>No trial failed.</p>")
    tasks = sorted({r["task"] for r in records})
    options = "".join(f"<option value='{e(t)}'>{e(t)}</option>" for t in tasks)
    out.append(
        "<h2>Trials</h2><div class=controls>"
        "<label><input type=checkbox id=only-failed> failures only</label> "
        f"<select id=task-filter><option value=''>all tasks</option>{options}</select> "
        "<span id=shown></span> shown</div>"
        "<table id=trials><thead><tr><th>task</th><th>trial</th><th>result</th><th>before | after</th>"
        "<th>metric</th><th>reason</th><th>replay</th></tr></thead><tbody>"
    )
    for record in sorted(records, key=lambda r: (r["task"], r["trial"])):
        ok = bool(record.get("success"))
        thumb = _image(folder / THUMBS / thumbnail_name(record["task"], record["trial"]),
                       f"{record['task']} trial {record['trial']}, before and after")  # fmt: skip
        out.append(
            f"<tr data-task='{e(record['task'])}' data-success='{str(ok).lower()}'>"
            f"<td>{e(record['task'])}</td><td class=num>{record['trial']}</td>"
            f"<td class={'ok' if ok else 'bad'}>{'success' if ok else 'failed'}</td><td>{thumb}</td>"
            f"<td>{e(_metric_text(record.get('metric') or {}))}</td>"
            f"<td class=reason>{e(str(record.get('reason') or ''))}</td>"
            f"<td class=cmd><code>{e(replay_command(record))}</code></td></tr>"
        )
    out.append("</tbody></table></body></html>\n")
    return "\n".join(out)


def write_report(folder: Path, output: Path | None = None) -> Path:
    """Write FOLDER/report.html (or `output`) from FOLDER/results.jsonl; returns its path."""
    from clasp_cli.bench.store import ResultStore
    from clasp_cli.dsl.task_library import default_tasks
    from clasp_cli.io_utils import write_text_atomic

    results = folder / "results.jsonl"
    records = list(ResultStore(results).load().values()) if results.is_file() else []
    if not records:
        raise FileNotFoundError(f"{folder / 'results.jsonl'} holds no trial records")
    library = default_tasks()
    requirements = {t.task.id: t.task.requirement for t in library if t.task.requirement}
    path = output or folder / "report.html"
    write_text_atomic(path, render_report(records, requirements, folder))
    return path


def write_thumbnail(result, path: Path, size: int = 112) -> None:
    """Before and after depth side by side, each `size` px, with keypoints (a bench trial's picture)."""
    import cv2
    import numpy as np

    from clasp_cli.io_utils import write_bytes_atomic
    from clasp_cli.pictures import DepthScale, colour_depth, draw_keypoints, png_bytes

    panels = []
    pairs = ((result.depth_before, result.keypoints), (result.depth_after, result.keypoints_after))
    scale = DepthScale.of(*[d for d, _ in pairs if d is not None])  # one scale for both
    for depth, kps in pairs:
        if depth is None:
            panels.append(np.full((size, size, 3), 255, np.uint8))
            continue
        rgb = cv2.resize(colour_depth(depth, scale), (size, size), interpolation=cv2.INTER_AREA)
        panels.append(draw_keypoints(rgb, kps, labels=False) if kps is not None else rgb)
    gap = np.full((size, 2, 3), 255, np.uint8)
    write_bytes_atomic(path, png_bytes(np.hstack([panels[0], gap, panels[1]])))
