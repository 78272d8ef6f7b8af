"""`clasp run`: one episode, end to end, with progress, pictures and a result record."""

from __future__ import annotations

import sys
from contextlib import nullcontext
from pathlib import Path

import typer

from clasp_cli.commands._choices import (
    PLANNER_HELP,
    BackendName,
    ConstrainName,
    InitialState,
    KeypointSource,
    PlannerName,
    ServerName,
    complete_garment,
    complete_task_id,
)
from clasp_cli.commands._common import (
    BACKEND_HELP,
    EXIT_INVALID,
    EXIT_OK,
    EXIT_TASK_FAILED,
    EXIT_USAGE,
    check_backend_option,
    console,
    err_console,
    fail,
    fail_dsl,
    load_plan_file,
    lookup_task,
    note,
    print_diagnostics,
    print_json,
    quiet,
    require_file,
    require_writable_dir,
    steps_column,
    task_library,
    verbose,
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


def _resolve_task(
    instruction: str,
    task_id: str | None,
    garment: str | None,
    plan_garment: str | None,
    seed: int = 0,
    variant: int | None = None,
):
    """The task file the instruction asks for, else a task derived from the instruction (its scene and
    success criterion read from it: planning/derive.py); (LoadedTask, derived YAML text or None)."""
    if task_id is not None:
        return lookup_task(task_id), None
    from clasp_cli.planning import resolve_task

    library = task_library()
    resolved = resolve_task(instruction, garment or plan_garment, library)
    if resolved is not None:
        return library[resolved.id], None
    if not instruction.strip():
        raise fail(
            "the plan file has no instruction and no task was given",
            "pass --task ID (see `clasp tasks list`) or an instruction",
            code=EXIT_USAGE,
        )
    from clasp_cli.planning.derive import DerivationError, derive_task, instance_flat_points

    try:
        flat = instance_flat_points(seed, variant)
        derived = derive_task(instruction, garment or plan_garment, library, flat)
    except DerivationError as exc:
        raise fail(exc.message, exc.hint) from None
    return derived.loaded, derived.yaml_text


def run(
    instruction: str = typer.Argument(None, help='What to do, e.g. "fold the towel". Optional with --task.'),
    task: str | None = typer.Option(
        None,
        "--task",
        "-t",
        help="Task id (default: resolved from the instruction).",
        autocompletion=complete_task_id,
    ),
    garment: str | None = typer.Option(
        None,
        "--garment",
        "-g",
        help="Garment category, when the instruction does not say.",
        autocompletion=complete_garment,
    ),
    variant: int | None = typer.Option(
        None,
        "--variant",
        min=0,
        max=49,
        help="Garment instance (default: drawn from the task's split with the seed).",
    ),
    seed: int = typer.Option(
        0, "--seed", "-s", min=0, help="Seed for the garment, initial state and everything random."
    ),
    plan_file: Path | None = typer.Option(
        None, "--plan", help="Run this hand-written plan (.clasp or .yaml) instead of planning."
    ),
    keypoints: KeypointSource = typer.Option(
        "model",
        "--keypoint-source",
        "--keypoints",
        help="model (the keypoint detector, default) or oracle (simulator ground truth).",
    ),
    planner: PlannerName = typer.Option("embedded", "--planner", help=PLANNER_HELP),
    lenient: bool = typer.Option(
        False,
        "--lenient",
        help="embedded: plan even when some words are not read (warned) instead of refusing.",
    ),
    llm_url: str | None = LLM_URL,
    model: str | None = MODEL,
    constrain: ConstrainName = CONSTRAIN,
    server: ServerName = SERVER,
    strict: bool = STRICT,
    timeout: float = TIMEOUT,
    retries: int = RETRIES,
    max_repairs: int = MAX_REPAIRS,
    budget: float = BUDGET,
    outdir: Path = typer.Option(
        Path("runs/latest"), "-o", "--output", "--outdir", help="Folder to write the episode's files into."
    ),
    export: Path | None = typer.Option(
        None, "--export", help="Also write the executed trajectory (JSON, close to ROS JointTrajectory) here."
    ),
    gif: bool = typer.Option(True, "--gif/--no-gif", help="Record an animated GIF of the episode."),
    arms: bool = typer.Option(
        False,
        "--arms",
        help="Solve the workspace's two arms in joint space for the episode (as clasp execute does for a "
        "real robot), draw them in episode.gif and write joints.json.",
    ),
    workspace_file: Path | None = typer.Option(
        None,
        "--workspace",
        "-w",
        help="--arms: the workspace file placing the arms and the receptacles the episode uses (default: "
        "built in).",
    ),
    resolution: float | None = typer.Option(
        None,
        "--resolution",
        min=1.0,
        max=10.0,
        help="Cloth node spacing in cm (default 2.5; coarser is faster, e.g. 4).",
    ),
    open_loop: bool = typer.Option(
        False, "--open-loop", help="Execute the plan whole, as the paper does (no observing between cycles)."
    ),
    max_cycles: int | None = typer.Option(
        None, "--max-cycles", min=1, help="Closed loop: most grasp ... release cycles (default: the task's)."
    ),
    backend: BackendName = typer.Option(DEFAULT_BACKEND, "--backend", help=BACKEND_HELP),
    initial_state: InitialState | None = typer.Option(
        None, "--initial-state", help="Start so (flat, rotated, crumpled) instead of the task's state."
    ),
    as_json: bool = typer.Option(False, "--json", help="Print the result record as JSON."),
    dry_run: bool = typer.Option(
        False,
        "--dry-run",
        help="Show the task and success criterion the episode would use (a task file's, or derived from "
        "the instruction) and stop.",
    ),
) -> None:
    """Run one episode: observe, detect keypoints, plan, validate, execute in the cloth simulation, and
    measure the task's success.

    Writes to OUTDIR: plan.clasp, keypoints.json, result.json, before.png / after.png (depth with
    keypoints) and episode.gif (with --arms, the arms drawn in it, and joints.json). Exit code 0 when
    the task succeeded, 3 when it ran but failed, 1 for bad input or a plan that does not validate, 2
    for usage errors.

    [bold]Examples[/]

      clasp run "fold the towel"

      clasp run "hang the towel on the hanger" --seed 3 -o runs/hang

      clasp run --task fold-tshirt --plan my_plan.clasp --export traj.json

      clasp run "fold the towel" --arms

      clasp run "fold the towel from top to bottom" --planner llm --model qwen2.5:7b
    """
    if keypoints not in ("oracle", "model"):
        raise fail(f"--keypoints must be oracle or model, not {keypoints!r}", code=EXIT_USAGE)
    from clasp_cli.planning.factory import PLANNERS, unknown_planner

    if planner not in PLANNERS:
        raise fail(unknown_planner(planner), code=EXIT_USAGE)
    backend = check_backend_option(backend)
    if not dry_run:
        require_writable_dir(outdir)
    if export is not None and not dry_run:
        require_writable_dir(export.parent, "--export")
    if workspace_file is not None and not arms:
        raise fail("--workspace places the arms: it needs --arms", code=EXIT_USAGE)
    workspace = _workspace(workspace_file) if arms else None
    if instruction is None and task is None and plan_file is None:
        raise fail(
            "give an instruction, --task ID or --plan FILE",
            'e.g. clasp run "fold the towel"',
            code=EXIT_USAGE,
        )
    from clasp_cli.dsl.diagnostics import DslError

    plan = load_plan_file(plan_file)
    loaded, derived_yaml = _resolve_task(
        instruction or (plan.instruction if plan else "") or "",
        task,
        garment,
        plan.garment if plan else None,
        seed,
        variant,
    )
    if workspace is not None:  # the episode runs in the arms' cell: its receptacles, as clasp execute
        from clasp_cli.robot.session import ExecuteError, task_in_workspace

        try:
            loaded = task_in_workspace(loaded, workspace, only_used=True)
        except ExecuteError as exc:
            raise fail(str(exc), code=EXIT_INVALID) from None
    if dry_run:
        _explain(loaded, derived_yaml, as_json)
        raise typer.Exit(EXIT_OK)
    if plan is not None and plan.garment != loaded.task.garment:
        raise fail(f"the plan is for a {plan.garment}, the task {loaded.task.id} for a {loaded.task.garment}")
    instruction = instruction or (
        plan.instruction if plan and plan.instruction else loaded.task.instructions[0]
    )

    from clasp_cli.episode import EpisodeSpec, run_episode

    options: dict = {"lenient": True} if lenient and planner == "embedded" else {}
    if planner == "llm":
        options = llm_planner_options(
            llm_url=llm_url, model=model, constrain=constrain, server=server, strict=strict,
            timeout=timeout, retries=retries, max_repairs=max_repairs, budget=budget,
        )  # fmt: skip
    spec = EpisodeSpec(
        task=loaded,
        instruction=instruction,
        seed=seed,
        variant=variant,
        keypoints=keypoints,
        planner=planner,
        planner_options=options,
        plan=plan,
        record_frames=gif,
        resolution=None if resolution is None else resolution / 100,
        open_loop=open_loop,
        max_cycles=max_cycles,
        backend=backend,
        initial_state=initial_state,
        primitives=workspace.primitives() if workspace is not None else None,
    )
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    with Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        steps_column(),
        TimeElapsedColumn(),
        console=err_console,
        transient=True,
        disable=as_json or quiet(),
    ) as progress:
        bar = progress.add_task(f"{loaded.task.id}: observing and planning", total=None)

        cycle = {"n": 1, "last": ""}

        def on_step(index, total, step):
            from clasp_cli.dsl.plan_text import step_text

            where = "" if open_loop else f"cycle {cycle['n']}{cycle['last']}, "
            progress.update(
                bar,
                total=total,
                completed=index,
                description=f"{where}step {index + 1}/{total}: {step_text(step)}",
            )

        def on_cycle(record):
            measure = record.get("measure") or {}
            cycle["n"] = record["cycle"] + 1
            cycle["last"] = f" (last: coverage ~{measure['coverage']:.2f})" if "coverage" in measure else ""
            note(
                f"cycle {record['cycle']} ({record['kind']}): {record['steps']} -> "
                f"{record['decision']['action']}: {record['decision']['why']}"
            )

        from clasp_cli.garments import GarmentError
        from clasp_cli.perception.errors import CheckpointError
        from clasp_cli.sim.initial import InitialStateError

        try:
            result = run_episode(spec, on_step=on_step, on_cycle=None if as_json else on_cycle)
        except DslError as exc:
            raise fail_dsl(exc) from None
        except (GarmentError, CheckpointError) as exc:
            raise fail(str(exc)) from None
        except InitialStateError as exc:  # the task file's scene has no room for the garment
            raise fail(f"{loaded.path}: {exc}") from None
    from clasp_cli.episode_files import write_episode

    for warning in result.planning.get("warnings", []):
        err_console.print(f"[yellow]warning:[/] {warning}")
    if verbose():
        for planner_note in result.planning.get("notes", []):
            err_console.print(f"[dim]note:[/] {planner_note}")
    arm_frames, arms_record = None, None
    if workspace is not None:
        arm_frames, arms_record = _solve_arms(result, workspace, as_json)
    files = write_episode(result, outdir, export, arms=arm_frames)
    if derived_yaml is not None:  # the derived task, to inspect or keep as a task file
        from clasp_cli.io_utils import write_text_atomic

        files["task"] = outdir / "task.yaml"
        write_text_atomic(files["task"], derived_yaml)
    record = result.record() | {"instruction": instruction, "files": {k: str(v) for k, v in files.items()}}
    if arms_record is not None:
        record["arms"] = arms_record
    if as_json:
        print_json(record)
    else:
        _summary(result, instruction, files)
    if result.stage in ("plan", "validate"):
        print_diagnostics([d for d in result.diagnostics if d.is_error][:10])
        raise typer.Exit(EXIT_INVALID)
    raise typer.Exit(EXIT_OK if result.success else EXIT_TASK_FAILED)


def _workspace(path: Path | None):
    """--arms: the workspace file (located errors), or the built-in one."""
    from clasp_cli.dsl.diagnostics import DslError
    from clasp_cli.robot.workspace import load_workspace

    if path is not None:
        require_file(path)
    try:
        return load_workspace(path)[0]
    except DslError as exc:
        raise fail_dsl(exc) from None


def _solve_arms(result, workspace, as_json: bool):
    """--arms: the arms solved for the episode's motion, and what to record of it. An episode the arms
    cannot play is not an error of the episode: it is said (and recorded), and the GIF has no arms.
    The GIF's frames show the motion the arms are sent (joints.json), by forward kinematics."""
    from clasp_cli.robot.arm_frames import solve_arm_frames
    from clasp_cli.robot.joint_space import RobotMotionError

    if not result.motion:  # it stopped before moving: nothing for the arms to do
        return None, {"solved": False, "why": "nothing was played"}
    try:
        with (
            err_console.status("solving the arms in joint space", spinner="dots")
            if not (as_json or quiet())
            else nullcontext()
        ):
            frames = solve_arm_frames(result.motion, result.motion_labels, result.frame_times, workspace)
    except RobotMotionError as exc:
        err_console.print(f"[yellow]warning:[/] the arms are not drawn: {exc}")
        return None, {"solved": False, "why": str(exc)}
    plan = frames.joint_plan
    return frames, {
        "solved": True,
        "duration_s": round(plan.duration, 3),
        "tracking_error_mm": round(plan.tracking_error_m * 1000, 3),
        "min_clearance_mm": round(plan.min_clearance_m * 1000, 1),
    }


def _explain(loaded, derived_yaml: str | None, as_json: bool) -> None:
    """--dry-run: which task and success criterion an episode would use, and where they come from."""
    task = loaded.task
    source = "derived" if derived_yaml is not None else "task"
    success = task.success.model_dump(mode="json")
    if as_json:
        print_json({"criterion_source": source, "task": task.id, "family": task.family,
                    "garment": task.garment, "scene": task.scene.receptacles(),
                    "initial_state": task.initial_state, "success": success,
                    "task_yaml": derived_yaml})  # fmt: skip
        return
    if derived_yaml is None:
        console.print(f"criterion_source: task ({task.id}, {loaded.path})", highlight=False)
        import yaml

        sys.stdout.write(yaml.safe_dump({"success": success}, sort_keys=False))
    else:
        console.print("criterion_source: derived (no task file asks for this instruction)", highlight=False)
        sys.stdout.write(derived_yaml)


def _summary(result, instruction: str, files: dict) -> None:
    from rich.table import Table

    verdict = "[green]success[/]" if result.success else "[red]failed[/]"
    console.print(
        f"[bold]{result.task}[/] ({result.garment} #{result.variant}, {result.split}, seed {result.seed})"
        f": {verdict}: {result.reason}",
        markup=True,
    )
    console.print(f"instruction: {instruction}", markup=False)
    if result.plan_text:
        console.print(result.plan_text.rstrip(), markup=False)
    table = Table(show_header=True, header_style="bold", box=None)
    table.add_column("metric")
    table.add_column("value", justify="right")
    for name, value in result.metric.items():
        table.add_row(name, f"{value:.4g}")
    for stage, seconds in result.timings.items():
        table.add_row(f"time: {stage}", f"{seconds:.2f} s")
    table.add_row("simulation steps", str(result.sim_steps))
    console.print(table)
    console.print("files: " + ", ".join(str(p) for p in files.values()), markup=False)


def register(app: typer.Typer) -> None:
    app.command(rich_help_panel="Episodes")(run)
