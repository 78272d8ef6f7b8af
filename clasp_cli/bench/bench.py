"""A benchmark run: trials -> records (appended durably) -> summary, table and plot in the output folder."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

from clasp_cli.bench.report import markdown_table, plot, summary
from clasp_cli.bench.runner import TrialConfig, TrialFn, run_local, run_ray, run_trial
from clasp_cli.bench.store import ResultStore
from clasp_cli.bench.trials import Trial, make_trials
from clasp_cli.io_utils import write_text_atomic

RESULTS = "results.jsonl"


class BenchFolderInUse(ValueError):
    """The output folder holds records this bench must not overwrite or mix with its own."""


def pending_trials(
    trials: list[Trial], store: ResultStore, resume: bool, identity: dict | None = None, force: bool = False
) -> list[Trial]:
    """The trials still to run. Without resume, a folder with finished trials is only emptied with
    `force`; with resume, its records must come from the same configuration (`identity`, stored in each
    record; records from before it was stored are taken as they are)."""
    done = store.load()
    if not resume:
        if done and not force:
            raise BenchFolderInUse(
                f"{store.path} already holds {len(done)} finished trial(s)",
                "continue them with --resume, overwrite them with --force, or choose another -o folder",
            )
        store.reset()
        return trials
    if identity is not None:
        for record in done.values():
            theirs = record.get("config")
            if theirs is not None and theirs != identity:
                differ = sorted(k for k in set(theirs) | set(identity) if theirs.get(k) != identity.get(k))
                raise BenchFolderInUse(
                    f"{store.path} was made with another configuration ({', '.join(differ)}: "
                    f"{', '.join(f'{k}={theirs.get(k)!r}' for k in differ)})",
                    "resume with the same options, or choose another -o folder",
                )
    return [t for t in trials if t.key not in done]


def run_bench(
    tasks,
    n_trials: int,
    out_dir: Path,
    config: TrialConfig | None = None,
    workers: int = 1,
    resume: bool = False,
    executor: str = "local",
    ray_address: str | None = None,
    base_seed: int = 0,
    fn: TrialFn = run_trial,
    on_start: Callable[[int, int], None] | None = None,
    on_record: Callable[[dict], None] | None = None,
    force: bool = False,
) -> dict:
    """Run (or resume) the bench; returns the summary. Files: results.jsonl, summary.json, table.md, plot."""
    config = config or TrialConfig()
    out_dir.mkdir(parents=True, exist_ok=True)
    store = ResultStore(out_dir / RESULTS)
    trials = make_trials(tasks, n_trials, base_seed)
    identity = config.identity() | {"base_seed": base_seed}
    todo = pending_trials(trials, store, resume, identity, force)
    if on_start is not None:
        on_start(len(trials), len(trials) - len(todo))
    if executor == "ray":
        stream = run_ray(todo, config, ray_address, fn)
    elif executor == "local":
        stream = run_local(todo, config, workers, fn)
    else:
        raise ValueError(f"unknown executor {executor!r}: use local or ray")
    from clasp_cli.provenance import provenance

    for record in stream:
        record["config"] = identity
        record["provenance"] = provenance()  # what ran this trial (a resumed bench may span commits)
        store.append(record)
        if on_record is not None:
            on_record(record)
    return write_reports(out_dir, tasks, trials, identity)


def write_reports(
    out_dir: Path, tasks, trials: list[Trial] | None = None, identity: dict | None = None
) -> dict:
    records = list(ResultStore(out_dir / RESULTS).load().values())
    if trials is not None:  # only this bench's trials, even if the folder holds more
        keys = {t.key for t in trials}
        records = [r for r in records if (r["task"], int(r["trial"])) in keys]
    requirements = {t.task.id: t.task.requirement for t in tasks if t.task.requirement}
    summ = summary(records, requirements)
    if identity is not None:
        summ["config"] = identity
    commits = sorted({str((r.get("provenance") or {}).get("commit")) for r in records})
    summ["commits"] = commits  # every commit the records came from: one, unless resumed across them
    write_text_atomic(out_dir / "summary.json", json.dumps(summ, indent=2) + "\n")
    write_text_atomic(out_dir / "table.md", markdown_table(summ) + "\n")
    plot(summ, out_dir / "table_ii.png")
    return summ
