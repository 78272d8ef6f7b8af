"""The benchmark machinery: trials, the durable store, resume after a kill, crashes, the report."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import pytest
from bench_fakes import crashing, quick

from clasp_cli.bench.bench import RESULTS, run_bench
from clasp_cli.bench.report import markdown_table, wilson_interval
from clasp_cli.bench.store import ResultStore
from clasp_cli.bench.trials import make_trials
from clasp_cli.dsl.task_library import default_tasks


def tasks(pattern="fold-towel,hang-towel,fold-towel-diagonal"):
    return default_tasks().select(pattern)


def test_trials_have_distinct_seeds_and_split_matched_instances():
    from clasp_cli.garments import variants

    trials = make_trials(tasks(), 10)
    assert len({t.seed for t in trials}) == len(trials)
    for t in trials:
        assert t.variant in variants(t.garment, "test" if t.split == "unseen" else "train")
    assert make_trials(tasks(), 10) == trials  # reproducible


def test_wilson_interval():
    low, high = wilson_interval(0, 10)
    assert low == 0 and 0.25 < high < 0.35
    low, high = wilson_interval(10, 10)
    assert high == 1 and 0.65 < low < 0.75
    assert wilson_interval(5, 10)[0] < 0.5 < wilson_interval(5, 10)[1]


def test_store_ignores_a_torn_last_line(tmp_path):
    store = ResultStore(tmp_path / RESULTS)
    store.append({"task": "a", "trial": 0, "success": True})
    with open(store.path, "ab") as handle:
        handle.write(b'{"task": "a", "trial": 1, "succ')  # killed mid-write
    assert list(store.load()) == [("a", 0)]
    store.append({"task": "a", "trial": 1, "success": False})
    assert list(store.load()) == [("a", 0), ("a", 1)]
    assert len(store.path.read_text().splitlines()) == 2


def test_run_and_resume_in_process(tmp_path):
    summ = run_bench(tasks(), 4, tmp_path, fn=quick)
    assert summ["trials"] == 12 and summ["successes"] == 6
    seen = []
    again = run_bench(tasks(), 6, tmp_path, resume=True, fn=quick, on_record=seen.append)
    assert len(seen) == 6 and again["trials"] == 18  # only the 6 new trials ran
    assert (tmp_path / "table.md").read_text().startswith("| group")
    assert (tmp_path / "table_ii.png").stat().st_size > 1000


def test_crashing_trial_is_recorded_and_the_bench_goes_on(tmp_path):
    summ = run_bench(tasks("fold-towel"), 3, tmp_path, fn=crashing)
    records = ResultStore(tmp_path / RESULTS).load()
    crashed = records[("fold-towel", 1)]
    assert (
        crashed["success"] is False and crashed["stage"] == "crash" and "no-such-planner" in crashed["reason"]
    )
    assert summ["trials"] == 3


def test_worker_processes(tmp_path):
    summ = run_bench(tasks("fold-towel"), 4, tmp_path, workers=2, fn=quick)
    assert summ["trials"] == 4


KILL_SCRIPT = """
import sys
sys.path.insert(0, {tests!r})
from pathlib import Path
from bench_fakes import slow
from clasp_cli.bench.bench import run_bench
from clasp_cli.dsl.task_library import default_tasks
run_bench(default_tasks().select("fold-towel,hang-towel"), 10, Path({out!r}), resume={resume}, fn=slow)
"""


def _bench_process(tmp_path, resume: bool):
    code = KILL_SCRIPT.format(tests=os.path.dirname(__file__), out=str(tmp_path), resume=resume)
    return subprocess.Popen([sys.executable, "-c", code], env=os.environ | {"CLASP_FAKE_DELAY": "0.1"})


def test_resume_after_kill_loses_and_duplicates_nothing(tmp_path):
    proc = _bench_process(tmp_path, resume=False)
    results = tmp_path / RESULTS
    deadline = time.time() + 60
    while time.time() < deadline and (not results.exists() or len(results.read_text().splitlines()) < 5):
        time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    partial = len(ResultStore(results).load())
    assert 5 <= partial < 20
    assert _bench_process(tmp_path, resume=True).wait(timeout=120) == 0
    lines = [json.loads(x) for x in results.read_text().splitlines() if x.strip()]
    keys = [(r["task"], r["trial"]) for r in lines]
    assert len(keys) == len(set(keys)) == 20  # every trial exactly once


POOL_SCRIPT = """
import sys
sys.path.insert(0, {tests!r})
from pathlib import Path
from bench_fakes import slow_noting_pid
from clasp_cli import cli
from clasp_cli.bench.bench import run_bench
from clasp_cli.dsl.task_library import default_tasks

import typer
app = typer.Typer()

@app.command()
def bench():  # `clasp` itself (its typer app, its main), with a bench of fake trials as its one command
    run_bench(default_tasks().select("fold-towel,hang-towel"), 50, Path({out!r}), workers=2,
              fn=slow_noting_pid)
cli.app_for = lambda argv: app
cli.main()
"""


def _alive(pid: int) -> bool:
    try:
        with open(f"/proc/{pid}/stat") as handle:  # a zombie (exited, not yet reaped) counts as gone
            return handle.read().rsplit(")", 1)[1].split()[0] not in ("Z", "X")
    except FileNotFoundError:
        return False


@pytest.mark.skipif(not os.path.isdir("/proc"), reason="reads process states from /proc")
@pytest.mark.parametrize("how", [signal.SIGTERM, signal.SIGKILL], ids=["SIGTERM", "SIGKILL"])
def test_a_killed_bench_leaves_no_worker_behind_and_keeps_its_trials(tmp_path, how):
    """SIGTERM unwinds `clasp` like Ctrl-C: the pool is stopped at once and the exit code is 143.
    SIGKILL allows no clean-up: the workers notice that their parent is gone and end themselves.
    Either way no worker runs on, and the finished trials stay in the store."""
    pids, out = tmp_path / "pids", tmp_path / "bench"
    pids.mkdir()
    code = POOL_SCRIPT.format(tests=os.path.dirname(__file__), out=str(out))
    env = os.environ | {"CLASP_FAKE_DELAY": "0.3", "CLASP_FAKE_PIDS": str(pids)}
    proc = subprocess.Popen([sys.executable, "-c", code], env=env, stderr=subprocess.PIPE, text=True)
    results = out / RESULTS
    deadline = time.time() + 60
    while time.time() < deadline and (not results.exists() or len(results.read_text().splitlines()) < 4):
        time.sleep(0.05)
    workers = [int(p.name) for p in pids.iterdir()]
    assert len(workers) == 2 and all(_alive(pid) for pid in workers)
    started = time.time()
    os.kill(proc.pid, how)
    stderr = proc.communicate(timeout=30)[1]
    if how == signal.SIGTERM:
        assert proc.returncode == 143 and "terminated" in stderr
        assert time.time() - started < 10, "it stops now, not after the queued trials"
    deadline = time.time() + 10
    while time.time() < deadline and any(_alive(pid) for pid in workers):
        time.sleep(0.1)
    assert not any(_alive(pid) for pid in workers)
    kept = ResultStore(results).load()
    assert 4 <= len(kept) < 100 and all(r["reason"] == "fake" for r in kept.values())


def test_markdown_table_has_paper_columns(tmp_path):
    summ = run_bench(tasks(), 2, tmp_path, fn=quick)
    table = markdown_table(summ)
    assert "Folding Towel" in table and "100.0" in table and "Direction" in table
    assert summ["table_ii"]["unseen_requirement"][1]["trials"] == 2  # fold-towel-diagonal pooled as direction


@pytest.mark.parametrize("argv", [["bench", "--executor", "nope"], ["bench", "--tasks", "nothing-*"]])
def test_bench_usage_errors(argv):
    from typer.testing import CliRunner

    from clasp_cli.cli import app

    assert CliRunner().invoke(app, argv).exit_code == 2


def test_every_record_and_the_summary_carry_the_bench_configuration(tmp_path):
    from clasp_cli.bench.runner import TrialConfig

    summ = run_bench(tasks("fold-towel"), 2, tmp_path, TrialConfig(open_loop=True), base_seed=3, fn=quick)
    for record in ResultStore(tmp_path / RESULTS).load().values():
        assert record["config"]["open_loop"] is True and record["config"]["base_seed"] == 3
    assert summ["config"] == record["config"]
    assert json.loads((tmp_path / "summary.json").read_text())["config"]["keypoints"] == "oracle"
    # and what produced them: the commit of this checkout and the engines' versions
    assert set(record["provenance"]) >= {"clasp", "commit", "python", "pybullet", "mujoco", "toppra"}
    assert summ["commits"] == [str(record["provenance"]["commit"])]


def test_finished_trials_are_not_overwritten_without_force(tmp_path):
    from clasp_cli.bench.bench import BenchFolderInUse

    run_bench(tasks("fold-towel"), 2, tmp_path, fn=quick)
    with pytest.raises(BenchFolderInUse, match="2 finished trial"):
        run_bench(tasks("fold-towel"), 2, tmp_path, fn=quick)
    assert len(ResultStore(tmp_path / RESULTS).load()) == 2  # untouched
    seen = []
    run_bench(tasks("fold-towel"), 1, tmp_path, fn=quick, force=True, on_record=seen.append)
    assert len(seen) == 1 and len(ResultStore(tmp_path / RESULTS).load()) == 1


@pytest.mark.parametrize(
    ("change", "field"),
    [({"base_seed": 1}, "base_seed"), ({"config": {"keypoints": "model"}}, "keypoints"),
     ({"config": {"open_loop": True}}, "open_loop")],
)  # fmt: skip
def test_resume_refuses_a_folder_made_with_another_configuration(tmp_path, change, field):
    from clasp_cli.bench.bench import BenchFolderInUse
    from clasp_cli.bench.runner import TrialConfig

    run_bench(tasks("fold-towel"), 2, tmp_path, fn=quick)
    config = TrialConfig(**change.get("config", {}))
    with pytest.raises(BenchFolderInUse, match=field):
        run_bench(
            tasks("fold-towel"),
            3,
            tmp_path,
            config,
            resume=True,
            base_seed=change.get("base_seed", 0),
            fn=quick,
        )
    seen = []
    run_bench(tasks("fold-towel"), 3, tmp_path, resume=True, fn=quick, on_record=seen.append)
    assert len(seen) == 1  # the same configuration resumes


def test_bench_cli_says_how_to_go_on_when_the_folder_is_in_use(tmp_path):
    from typer.testing import CliRunner

    from clasp_cli.cli import app

    ResultStore(tmp_path / RESULTS).append({"task": "fold-towel", "trial": 0, "success": True})
    result = CliRunner().invoke(app, ["bench", "--tasks", "fold-towel", "--trials", "1", "-o", str(tmp_path)])
    assert result.exit_code == 2
    assert "already holds 1 finished trial" in result.output and "--resume" in result.output


def test_an_initial_state_override_reaches_every_trial_and_the_configuration():
    from clasp_cli.bench.runner import TrialConfig

    plain, rotated = TrialConfig(), TrialConfig(initial_state="rotated")
    assert "initial_state" not in plain.identity()  # older benches resume unchanged
    assert rotated.identity()["initial_state"] == "rotated"


def test_run_trial_starts_the_episode_in_the_overridden_state(monkeypatch):
    import clasp_cli.episode as episode
    from clasp_cli.bench.runner import TrialConfig, run_trial
    from clasp_cli.bench.trials import Trial

    seen = {}

    def fake_run_episode(spec, **_):
        seen["state"] = spec.initial_state
        raise RuntimeError("stop here")

    monkeypatch.setattr(episode, "run_episode", fake_run_episode)
    trial = Trial("fold-towel", 0, 1, "towel", 3, "seen")
    record = run_trial(trial, TrialConfig(initial_state="rotated"))
    assert seen == {"state": "rotated"} and record["stage"] == "crash"


def test_a_resolution_override_reaches_every_trial_its_identity_and_its_replay_command(monkeypatch):
    import clasp_cli.episode as episode
    from clasp_cli.bench.html_report import replay_command
    from clasp_cli.bench.runner import TrialConfig, run_trial
    from clasp_cli.bench.trials import Trial

    assert "resolution" not in TrialConfig().identity()  # older benches resume unchanged
    coarse = TrialConfig(resolution=0.03)
    assert coarse.identity()["resolution"] == 0.03
    seen = {}

    def fake_run_episode(spec, **_):
        seen["resolution"] = spec.resolution
        raise RuntimeError("stop here")

    monkeypatch.setattr(episode, "run_episode", fake_run_episode)
    run_trial(Trial("fold-towel", 0, 1, "towel", 3, "seen"), coarse)
    assert seen == {"resolution": 0.03}
    record = {"task": "fold-towel", "seed": 1, "variant": 3, "config": coarse.identity()}
    assert "--resolution 3" in replay_command(record)  # clasp run takes it in cm
