"""`clasp plan`: turn an instruction into a checked plan (embedded offline planner, or an LLM)."""

from __future__ import annotations

import sys
from pathlib import Path

import typer

from clasp_cli.commands._choices import (
    PLANNER_HELP,
    ConstrainName,
    PlanForm,
    PlannerName,
    ServerName,
    complete_garment,
    complete_task_id,
)
from clasp_cli.commands._common import (
    EXIT_INVALID,
    EXIT_USAGE,
    err_console,
    fail,
    load_keypoints_file,
    note,
    print_diagnostics,
    print_json,
    task_library,
)
from clasp_cli.commands._llm_options import (
    BUDGET,
    CONSTRAIN,
    LLM_PANEL,
    LLM_URL,
    MAX_REPAIRS,
    MODEL,
    RETRIES,
    SERVER,
    STRICT,
    TIMEOUT,
    llm_planner_options,
)
from clasp_cli.garments.ontology import category_list


def plan(
    instruction: str = typer.Argument(..., help='What to do, e.g. "fold the towel from top to bottom".'),
    garment: str | None = typer.Option(
        None,
        "--garment",
        "-g",
        help=f"{category_list()}, when the instruction does not say.",
        autocompletion=complete_garment,
    ),
    keypoints: Path | None = typer.Option(
        None,
        "--keypoints",
        "-k",
        help="Detected keypoints JSON: plan with the visible ones, their positions.",
    ),
    task: str | None = typer.Option(
        None,
        "--task",
        "-t",
        help="Check against this task's scene (default: resolved from the instruction).",
        autocompletion=complete_task_id,
    ),
    planner: PlannerName = typer.Option("embedded", "--planner", "-p", help=PLANNER_HELP),
    output_format: PlanForm = typer.Option("text", "--format", "-f", help="text (.clasp form) or yaml."),
    as_json: bool = typer.Option(False, "--json", help="Print the plan and the planner's record as JSON."),
    output: Path | None = typer.Option(
        None, "--output", "-o", help="Write the plan to this file (.clasp, or .yaml for the YAML form)."
    ),
    embed: bool = typer.Option(
        False, "--embed", help="embedded: retrieve with sentence embeddings (needs the \\[embed] extra)."
    ),
    lenient: bool = typer.Option(
        False,
        "--lenient",
        help="embedded: plan even when the rules do not read some words (a warning names them) "
        "instead of refusing.",
    ),
    camera_width: float = typer.Option(
        0.9,
        "--camera-width",
        min=0.01,
        max=100.0,
        help="embedded: metres the 224 px image spans, for 'leave 5 cm'.",
    ),
    llm_url: str | None = LLM_URL,
    model: str | None = MODEL,
    constrain: ConstrainName = CONSTRAIN,
    server: ServerName = SERVER,
    strict: bool = STRICT,
    max_repairs: int = MAX_REPAIRS,
    reasoning: bool = typer.Option(
        False, "--reasoning", help="A chain-of-thought turn first.", rich_help_panel=LLM_PANEL
    ),
    timeout: float = TIMEOUT,
    retries: int = RETRIES,
    budget: float = BUDGET,
) -> None:
    """Plan an instruction: print a plan that passes `clasp validate`, or fail with exit code 1.

    embedded (default, offline): rules read garment, family, fold direction, position and times;
    the closest seen task's example is adapted on the garment's geometry.

    llm: an OpenAI-compatible server writes the plan (API key from $CLASP_LLM_API_KEY or
    $OPENAI_API_KEY); the checker's diagnostics go back to it for repair.

    A plan that does not check is never printed. Edit the written file and run it with
    `clasp run --plan FILE`.

    [bold]Examples[/]

      clasp plan "fold the towel"

      clasp plan "fold the T-shirt in half from left to right" -o shirt.clasp

      clasp plan "fold the towel in thirds" --keypoints keypoints.json --format yaml

      clasp plan "hang the skirt on the hanger" --json

      clasp plan "fold the towel from top to bottom" --planner llm --model qwen2.5:7b --constrain json

      clasp plan "fold the towel in thirds" -p llm --llm-url http://localhost:8080/v1 --constrain grammar
    """
    from clasp_cli.dsl.plan_text import plan_to_text
    from clasp_cli.dsl.plan_yaml import plan_to_yaml
    from clasp_cli.garments.ontology import canonical_garment
    from clasp_cli.planning import PlanningError, make_planner
    from clasp_cli.planning.factory import PLANNERS, unknown_planner

    if planner not in PLANNERS:
        raise fail(unknown_planner(planner), code=EXIT_USAGE)
    if output_format not in ("text", "yaml"):
        raise fail(f"--format must be text or yaml, not {output_format!r}", code=EXIT_USAGE)
    llm_options = llm_planner_options(
        llm_url=llm_url, model=model, constrain=constrain, server=server, strict=strict, timeout=timeout,
        retries=retries, max_repairs=max_repairs, budget=budget,
    )  # fmt: skip
    canonical = None
    if garment is not None:
        canonical = canonical_garment(garment)
        if canonical is None:
            raise fail(f"unknown garment {garment!r}", f"choose {category_list()}", code=EXIT_USAGE)
    kps = load_keypoints_file(keypoints) if keypoints is not None else None
    library = task_library()
    scene = None
    if task is not None:
        if task not in library:
            raise fail(f"unknown task {task!r}", "see `clasp tasks list`", code=EXIT_USAGE)
        scene = library[task].task.scene
    if embed and planner == "embedded":
        from clasp_cli.planning.embedded.embedding import available

        if not available():
            raise fail(
                "--embed needs the optional extra", "pip install 'clasp-cloth[embed]'", code=EXIT_USAGE
            )
    options = (
        {"embed": embed, "camera_width_m": camera_width, "lenient": lenient}
        if planner == "embedded"
        else {**llm_options, "reasoning": reasoning}
    )
    try:
        chosen = make_planner(planner, **options)
        result = chosen.plan(instruction, canonical, kps, library, scene)
    except ValueError as exc:
        raise fail(str(exc), code=EXIT_USAGE) from None
    except PlanningError as exc:
        print_diagnostics(exc.diagnostics)
        if as_json:
            print_json({"ok": False, "error": exc.message, "hint": exc.hint,
                        "record": exc.record.to_dict() if exc.record else None})  # fmt: skip
        raise fail(exc.message, exc.hint, code=EXIT_INVALID) from None

    text = plan_to_text(result.plan)
    yaml_text = plan_to_yaml(result.plan)
    if output is not None:
        from clasp_cli.io_utils import write_text_atomic

        as_yaml = output.suffix in (".yaml", ".yml") or output_format == "yaml"
        write_text_atomic(output, yaml_text if as_yaml else text)
    if as_json:
        print_json(
            {
                "ok": True,
                "plan": text,
                "plan_yaml": yaml_text,
                "garment": result.garment,
                "family": result.family,
                "task": result.task_id,
                "warnings": [d.to_dict() for d in result.diagnostics],
                "record": result.record.to_dict(),
            }
        )
    else:
        print_diagnostics(result.diagnostics)
        # Plain stdout, not rich: a plan must never be wrapped (`clasp plan ... > plan.clasp`).
        sys.stdout.write(yaml_text if output_format == "yaml" else text)
        for planner_note in result.record.notes:
            note(f"[yellow]note:[/] {planner_note}")
        for warning in result.record.warnings:
            err_console.print(f"[yellow]warning:[/] {warning}")
        if output is not None:
            err_console.print(f"[green]wrote[/] {output}; run it with `clasp run --plan {output}`")


def register(app: typer.Typer) -> None:
    app.command(rich_help_panel="Plans and tasks")(plan)
