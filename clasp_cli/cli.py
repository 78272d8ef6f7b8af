"""The `clasp` command line: argument parsing, rich output and exit codes only.

Every command lives in clasp_cli/commands/; this module just assembles them. Exit codes everywhere:
0 ok, 1 bad input / failed validation, 2 usage error, 3 (run) executed but the task failed.
"""

from __future__ import annotations

import typer

from clasp_cli import __version__

app = typer.Typer(
    name="clasp",
    help="CLASP: general-purpose robot clothes manipulation with semantic keypoints.\n\n"
    "Plan in a declarative language over keypoints, execute in a PyBullet cloth world, measure success.",
    no_args_is_help=True,
    add_completion=False,
    rich_markup_mode="rich",
    pretty_exceptions_enable=False,
)


def _version(value: bool) -> None:
    if value:
        typer.echo(f"clasp {__version__}")
        raise typer.Exit(0)


@app.callback()
def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version."
    ),
) -> None:
    """CLASP command line."""


def _register() -> None:
    # Imported here, not at the top, so each command module stays the single place that defines it.
    from clasp_cli.commands import register_all

    register_all(app)


_register()


def main() -> None:
    app()
