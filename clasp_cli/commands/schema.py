"""`clasp schema`: print the JSON Schema of plans, tasks, primitives, keypoints, workspace or trajectory
files."""

from __future__ import annotations

import typer

from clasp_cli.commands._choices import SchemaKind
from clasp_cli.commands._common import fail, print_json


def schema(
    kind: SchemaKind = typer.Argument(
        ...,
        help="plan, task, primitive, keypoints, plan-model (the internal model), workspace (clasp execute's "
        "cell), multidof, waypoints or joint-trajectory (its trajectory files).",
    ),
) -> None:
    """Print a JSON Schema generated from the pydantic models, for editors and tools.

    Point yaml-language-server at it with a first line such as
    `# yaml-language-server: $schema=plan.schema.json`.

    [bold]Examples[/]

      clasp schema plan > plan.schema.json

      clasp schema task
    """
    from clasp_cli.dsl.schema import SCHEMAS

    if kind not in SCHEMAS:
        raise fail(f"unknown schema {kind!r}", f"choose one of: {', '.join(SCHEMAS)}", code=2)
    print_json(SCHEMAS[kind]())


def register(app: typer.Typer) -> None:
    app.command(rich_help_panel="Plans and tasks")(schema)
