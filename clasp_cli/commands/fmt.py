"""`clasp fmt`: convert a plan between the text and YAML forms (losslessly), or normalise it."""

from __future__ import annotations

from pathlib import Path

import typer

from clasp_cli.commands._choices import FmtForm
from clasp_cli.commands._common import fail, fail_dsl, require_file


def fmt(
    file: Path = typer.Argument(..., help="A plan file (.clasp or .yaml)."),
    to: FmtForm | None = typer.Option(
        None,
        "--to",
        "--format",
        help="Output form: clasp or yaml (default: the other form, or the output file's suffix).",
    ),
    output: Path | None = typer.Option(None, "-o", "--output", help="Write here instead of standard output."),
) -> None:
    """Rewrite a plan in the text form (.clasp) or the YAML form; both parse into the same model.

    Descriptor aliases become canonical names ("left cuff" -> "left sleeve").

    [bold]Examples[/]

      clasp fmt plan.clasp --to yaml -o plan.yaml

      clasp fmt plan.yaml            # prints the .clasp form
    """
    from clasp_cli.dsl.diagnostics import DslError
    from clasp_cli.dsl.files import load_plan
    from clasp_cli.dsl.plan_text import plan_to_text
    from clasp_cli.dsl.plan_yaml import plan_to_yaml

    require_file(file)
    try:
        plan, _ = load_plan(file)
    except DslError as exc:
        raise fail_dsl(exc) from None
    if to is None:
        if output is not None and output.suffix in (".yaml", ".yml", ".clasp"):
            to = "clasp" if output.suffix == ".clasp" else "yaml"
        else:
            to = "clasp" if file.suffix in (".yaml", ".yml") else "yaml"
    if to not in ("clasp", "yaml"):
        raise fail(f"--to must be clasp or yaml, not {to!r}", code=2)
    from clasp_cli.dsl.plan_text import UnwritableName

    try:
        text = plan_to_text(plan) if to == "clasp" else plan_to_yaml(plan)
    except UnwritableName as exc:
        raise fail(f"{file}: {exc}") from None
    if output is None:
        typer.echo(text, nl=False)
    else:
        from clasp_cli.io_utils import write_text_atomic

        write_text_atomic(output, text)


def register(app: typer.Typer) -> None:
    app.command(rich_help_panel="Plans and tasks")(fmt)
