"""`clasp report`: a bench folder as one self-contained HTML page."""

from __future__ import annotations

from pathlib import Path

import typer

from clasp_cli.commands._common import EXIT_USAGE, console, fail, print_json


def report(
    folder: Path = typer.Argument(..., help="A bench folder (holding results.jsonl)."),
    output: Path | None = typer.Option(
        None, "-o", "--output", help="Where to write the page (default: FOLDER/report.html)."
    ),
    as_json: bool = typer.Option(False, "--json", help="Print {'report': path} as JSON."),
) -> None:
    """Write a bench folder's report: Table II with 95% intervals beside the paper's numbers, the per-task
    table, the failure kinds and one row per trial (its before|after picture when the bench was run with
    --report, metric, reason, and the `clasp run` command that replays it). One file, everything inline.

    [bold]Examples[/]

      clasp report results/full

      clasp report docs/bench/t10-all -o /tmp/report.html
    """
    if not folder.is_dir():
        raise fail(
            f"{folder} is not a folder", "pass a bench output folder (clasp bench -o FOLDER)", code=EXIT_USAGE
        )
    from clasp_cli.bench.html_report import write_report

    try:
        page = write_report(folder, output)
    except FileNotFoundError as exc:
        raise fail(str(exc), "run `clasp bench -o FOLDER` first") from None
    if as_json:
        print_json({"report": str(page)})
    else:
        console.print(f"wrote {page}", markup=False)


def register(app: typer.Typer) -> None:
    app.command(rich_help_panel="Episodes")(report)
