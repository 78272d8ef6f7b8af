"""`clasp bench`: run tasks for many trials and report a Table II-style summary."""

from __future__ import annotations

from pathlib import Path

import typer

from clasp_cli.commands._choices import (
    PLANNER_HELP,
    BackendName,
    ConstrainName,
    ExecutorName,
    InitialState,
    KeypointSource,
    PlannerName,
    ServerName,
)
from clasp_cli.commands._common import (
    BACKEND_HELP,
    EXIT_USAGE,
    check_backend_option,
    console,
    err_console,
    fail,
    fail_dsl,
    print_json,
    quiet,
    require_writable_dir,
    task_library,
)
from clasp_cli.commands._llm_options import (
    BUDGET,
    CONSTRAIN,
    LLM_URL,
    MAX_REPAIRS,
    MODEL,
    RETRIES,
    SERVER,
    STRICT,
    TIMEOUT,
    llm_planner_options,
)
from clasp_cli.sim import DEFAULT_BACKEND


def bench(
    tasks: str | None = typer.Option(
        None,
        "--tasks",
        help="Glob(s) over task ids, comma-separated (default: all), e.g. 'fold-*,hang-towel'.",
    ),
    trials: int = typer.Option(120, "--trials", "-n", min=1, help="Trials per task (the paper used 120)."),
    workers: int = typer.Option(1, "--workers", "-w", min=1, help="Worker processes."),
    keypoints: KeypointSource = typer.Option(
        "oracle",
        "--keypoint-source",
        "--keypoints",
        help="oracle (simulator ground truth) or model (the detector).",
    ),
    planner: PlannerName = typer.Option("embedded", "--planner", help=PLANNER_HELP),
    model: str | None = MODEL,
    llm_url: str | None = LLM_URL,
    constrain: ConstrainName = CONSTRAIN,
    server: ServerName = SERVER,
    strict: bool = STRICT,
    timeout: float = TIMEOUT,
    retries: int = RETRIES,
    max_repairs: int = MAX_REPAIRS,
    budget: float = BUDGET,
    outdir: Path = typer.Option(
        Path("results"), "-o", "--output", "--outdir", help="Folder for results.jsonl and the reports."
    ),
    force: bool = typer.Option(
        False, "--force", help="Start afresh in an OUTDIR that holds finished trials (they are deleted)."
    ),
    resume: bool = typer.Option(
        False, "--resume", help="Continue a killed bench in OUTDIR: finished trials are kept, the rest run."
    ),
    executor: ExecutorName = typer.Option(
        "local", "--executor", help="local (process pool) or ray (needs clasp\\[ray])."
    ),
    ray_address: str | None = typer.Option(None, "--ray-address", help="Ray cluster address."),
    seed: int = typer.Option(
        0, "--seed", min=0, help="Base seed: trial seeds derive from it, the task and the index."
    ),
    open_loop: bool = typer.Option(
        False, "--open-loop", help="Execute each plan whole, as the paper does (no observing between cycles)."
    ),
    max_cycles: int | None = typer.Option(
        None, "--max-cycles", min=1, help="Closed loop: most grasp ... release cycles an episode may run."
    ),
    audit_coverage: bool = typer.Option(
        False,
        "--audit-coverage",
        help="Also record the simulator's truth after every cycle: the true coverage, to compare with the "
        "loop's estimate, and how far each seen keypoint lies from its true place (analysis only: the "
        "loop never decides on them).",
    ),
    backend: BackendName = typer.Option(DEFAULT_BACKEND, "--backend", help=BACKEND_HELP),
    initial_state: InitialState | None = typer.Option(
        None,
        "--initial-state",
        help="Start every task so (flat, rotated: an arbitrary yaw, crumpled) instead of its file's state.",
    ),
    resolution: float | None = typer.Option(
        None,
        "--resolution",
        min=1.0,
        max=6.0,
        help="Cloth node spacing in cm for every trial (default: the garments' 2.5; coarser is faster).",
    ),
    report: bool = typer.Option(
        False,
        "--report",
        help="Also record each trial's before|after picture and write OUTDIR/report.html, a "
        "self-contained page (see `clasp report`).",
    ),
    as_json: bool = typer.Option(False, "--json", help="Print the summary as JSON."),
) -> None:
    """Run each task for N trials with distinct seeds and garment instances (test instances for
        unseen-object tasks); report success rates with 95% confidence intervals laid out like the paper's
        Table II, beside the paper's numbers (measured on a different simulator).

        Writes OUTDIR/results.jsonl (one line per trial, fsync'd as it finishes), summary.json, table.md and
        table_ii.png. A killed bench continues with --resume: no trial lost or counted twice. Every record
    stores the bench's configuration (base seed, keypoint source, planner and its options, open or closed
    loop, cycle budget); --resume refuses a folder made with another one, and a folder with finished trials
    is only started afresh with --force.

        [bold]Examples[/]

          clasp bench --trials 3

          clasp bench --tasks 'fold-towel*' --trials 20 --workers 2 -o results/fold

          clasp bench --trials 120 --workers 2 --resume -o results/full

          clasp bench --trials 120 --executor ray --ray-address auto --resume -o results/table2-120
    """
    from clasp_cli.planning.factory import PLANNERS, unknown_planner

    if keypoints not in ("oracle", "model"):
        raise fail(f"--keypoints must be oracle or model, not {keypoints!r}", code=EXIT_USAGE)
    if planner not in PLANNERS:
        raise fail(unknown_planner(planner), code=EXIT_USAGE)
    backend = check_backend_option(backend)
    require_writable_dir(outdir)
    if executor not in ("local", "ray"):
        raise fail(f"--executor must be local or ray, not {executor!r}", code=EXIT_USAGE)
    if executor == "ray":
        from clasp_cli.ray_executor import RayMissing, require_ray

        try:
            require_ray()  # before the folder is touched or a trial runs
        except RayMissing as exc:
            raise fail(str(exc), exc.hint) from None
    from clasp_cli.bench.bench import BenchFolderInUse, run_bench
    from clasp_cli.bench.report import markdown_table
    from clasp_cli.bench.runner import TrialConfig
    from clasp_cli.dsl.diagnostics import DslError

    try:
        selected = task_library().select(tasks)
    except DslError as exc:
        raise fail_dsl(exc) from None
    if not selected:
        raise fail(f"no task matches {tasks!r}", "see `clasp tasks list`", code=EXIT_USAGE)
    options = {}
    if planner == "llm":  # the embedded planner's records keep an empty option set (resume compares it)
        options = llm_planner_options(
            llm_url=llm_url, model=model, constrain=constrain, server=server, strict=strict,
            timeout=timeout, retries=retries, max_repairs=max_repairs, budget=budget,
        )  # fmt: skip
    config = TrialConfig(
        keypoints=keypoints,
        planner=planner,
        planner_options=options,
        open_loop=open_loop,
        max_cycles=max_cycles,
        audit_coverage=audit_coverage,
        backend=backend,
        # absolute: a Ray worker writes the pictures from its own working folder
        thumbnail_dir=str(outdir.resolve() / "thumbs") if report else None,
        initial_state=initial_state,
        resolution=None if resolution is None else resolution / 100,
    )
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    tally = {"ok": 0, "n": 0}
    with Progress(
        TextColumn("[bold]bench"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.description}"),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=err_console,
        disable=as_json or quiet(),
    ) as progress:
        bar = progress.add_task("", total=None)

        def on_start(total: int, done: int) -> None:
            progress.update(bar, total=total, completed=done)

        def on_record(record: dict) -> None:
            tally["n"] += 1
            tally["ok"] += bool(record.get("success"))
            progress.update(
                bar,
                advance=1,
                description=f"{record['task']} #{record['trial']}: "
                f"{'ok' if record.get('success') else 'fail'}  ({tally['ok']}/{tally['n']} ok)",
            )

        try:
            summ = run_bench(
                selected,
                trials,
                outdir,
                config,
                workers,
                resume,
                executor,
                ray_address,
                seed,
                on_start=on_start,
                on_record=on_record,
                force=force,
            )
        except BenchFolderInUse as exc:
            raise fail(exc.args[0], exc.args[1], code=EXIT_USAGE) from None
        except RuntimeError as exc:  # also Ray's: missing, or no cluster at --ray-address (with a hint)
            raise fail(str(exc), getattr(exc, "hint", None)) from None
    if report:
        from clasp_cli.bench.html_report import write_report

        page = write_report(outdir)
        if not as_json:
            console.print(f"report: {page}", markup=False)
    if as_json:
        print_json(summ)
        return
    console.print(markdown_table(summ), markup=False)
    console.print(
        f"{summ['successes']}/{summ['trials']} trials succeeded; mean episode wall time "
        f"{summ['mean_episode_wall_time_s']} s; files in {outdir}/",
        markup=False,
    )


def register(app: typer.Typer) -> None:
    app.command(rich_help_panel="Episodes")(bench)
