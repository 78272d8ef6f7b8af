"""`clasp validate`: check plan and task files."""

from __future__ import annotations

from pathlib import Path

import typer

from clasp_cli.commands._choices import complete_task_id
from clasp_cli.commands._common import (
    EXIT_INVALID,
    EXIT_OK,
    console,
    load_keypoints_file,
    lookup_task,
    print_diagnostics,
    print_json,
    require_file,
)


def validate(
    files: list[Path] = typer.Argument(..., help="Plan files (.clasp, .yaml) and task files (tasks/*.yaml)."),
    task: str | None = typer.Option(
        None,
        "--task",
        "-t",
        help="Check plans against this task's scene (its receptacles) and garment.",
        autocompletion=complete_task_id,
    ),
    keypoints: Path | None = typer.Option(
        None,
        "--keypoints",
        "-k",
        help="Keypoints JSON: every contact point must be among its detected, visible keypoints.",
    ),
    as_json: bool = typer.Option(False, "--json", help="Print machine-readable diagnostics."),
) -> None:
    """Validate plans and task files: syntax, schema, then semantics.

    Every problem is reported with file:line:column, the offending text and a hint. Exit code 0 when
    valid (warnings allowed), 1 when invalid, 2 on usage errors.

    [bold]Examples[/]

      clasp validate plan.clasp

      clasp validate tasks/*.yaml

      clasp validate plan.yaml --task hang-towel --keypoints keypoints.json --json
    """
    from clasp_cli.dsl.diagnostics import has_errors
    from clasp_cli.dsl.files import validate_path

    for path in files:
        require_file(path)
    task_spec = lookup_task(task).task if task is not None else None
    kps = load_keypoints_file(keypoints) if keypoints is not None else None
    results = {str(path): validate_path(path, task_spec, kps) for path in files}
    invalid = [name for name, diags in results.items() if has_errors(diags)]
    if as_json:
        print_json(
            {
                "valid": not invalid,
                "files": [
                    {"file": name, "valid": not has_errors(d), "diagnostics": [x.to_dict() for x in d]}
                    for name, d in results.items()
                ],
            }
        )
    else:
        for name, diags in results.items():
            print_diagnostics(diags)
            if not has_errors(diags):
                warn = sum(1 for d in diags if not d.is_error)
                console.print(f"[green]ok[/] {name}" + (f" ({warn} warning(s))" if warn else ""))
    raise typer.Exit(EXIT_INVALID if invalid else EXIT_OK)


def register(app: typer.Typer) -> None:
    app.command(rich_help_panel="Plans and tasks")(validate)
