"""The bench's HTML report: one self-contained page, data escaped, loads in a real headless Chromium."""

from __future__ import annotations

import re
import shutil
import subprocess

import pytest
from typer.testing import CliRunner

from clasp_cli.bench.html_report import render_report, replay_command, thumbnail_name, write_report
from clasp_cli.cli import app

CONFIG = {"keypoints": "oracle", "planner": "embedded", "planner_options": {}, "open_loop": False,
          "max_cycles": None, "backend": "mujoco", "base_seed": 0}  # fmt: skip


def records() -> list[dict]:
    outcomes = {"fold-towel": [True, True], "hang-towel": [True, False], "place-skirt": [False]}
    bad = "<script>alert('x')</script> fell off"
    out = []
    for task, results in outcomes.items():
        for trial, ok in enumerate(results):
            record = {"task": task, "trial": trial, "seed": 100 + trial, "garment": task.split("-")[1]}
            record |= {"variant": 3, "split": "seen", "success": ok, "stage": "done" if ok else "evaluate"}
            record |= {"reason": "fine" if ok else bad, "metric": {"error": 0.02}, "config": CONFIG}
            out.append(record | {"provenance": {"commit": "abc123"}})
    return out


def write_folder(tmp_path, with_thumbnail: bool = True):
    import json

    folder = tmp_path / "bench"
    folder.mkdir()
    (folder / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records()))
    if with_thumbnail:
        import cv2
        import numpy as np

        (folder / "thumbs").mkdir()
        cv2.imwrite(str(folder / "thumbs" / thumbnail_name("fold-towel", 0)), np.zeros((8, 18, 3), np.uint8))
    return folder


def test_the_page_has_a_row_per_task_and_per_trial_and_escapes_record_text(tmp_path):
    page = render_report(records(), {}, write_folder(tmp_path))
    per_task = page.split("id=per-task")[1].split("</table>")[0]
    assert per_task.count("<tr>") == 3 + 1  # header + one per task
    assert page.count("<tr data-task=") == 5
    assert "<script>alert" not in page and "&lt;script&gt;alert" in page
    assert page.count("data:image/png;base64,") == 1  # the one thumbnail; the others say so
    assert "no picture" in page and "http" not in re.sub(r"https?://[^\s\"']*w3\.org", "", page)


def test_the_replay_command_names_what_makes_the_trial_again():
    command = replay_command(records()[3])
    assert command == "clasp run --task hang-towel --seed 101 --variant 3 --keypoints oracle --backend mujoco"


def test_clasp_report_writes_the_page_and_refuses_a_folder_without_records(tmp_path):
    folder = write_folder(tmp_path, with_thumbnail=False)
    result = CliRunner().invoke(app, ["report", str(folder)])
    assert result.exit_code == 0, result.output
    assert (folder / "report.html").read_text().startswith("<!doctype html>")
    empty = tmp_path / "empty"
    empty.mkdir()
    assert CliRunner().invoke(app, ["report", str(empty)]).exit_code == 1
    assert CliRunner().invoke(app, ["report", str(tmp_path / "missing")]).exit_code == 2


CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome")


@pytest.mark.skipif(CHROMIUM is None, reason="no Chromium (Debian: apt-get install chromium; .ci/run does)")
def test_the_page_loads_in_headless_chromium_without_console_errors(tmp_path):
    page = write_report(write_folder(tmp_path))
    run = subprocess.run(
        [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--enable-logging=stderr", "--v=0",
         "--virtual-time-budget=3000", "--dump-dom", page.as_uri()],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert run.returncode == 0, run.stderr[-2000:]
    dom = run.stdout
    assert 'data-errors="0"' in dom and 'data-ready="1"' in dom  # the script ran, and raised nothing
    console = [line for line in run.stderr.splitlines() if "CONSOLE" in line or "Uncaught" in line]
    assert console == []
    per_task = dom.split('id="per-task"')[1].split("</table>")[0]
    assert per_task.count("<tr>") == 4  # header + one row per task
    assert re.search(r'<span id="shown">5</span>', dom)  # the trial filter counted the rows
