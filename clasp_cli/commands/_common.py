"""Shared pieces of the commands: printing diagnostics, exit codes, reading common inputs."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import TYPE_CHECKING

import typer

from clasp_cli.dsl.diagnostics import Diagnostic, DslError

if TYPE_CHECKING:
    from rich.console import Console

EXIT_OK, EXIT_INVALID, EXIT_USAGE, EXIT_TASK_FAILED = 0, 1, 2, 3

# `console` (results: stdout) and `err_console` (errors, warnings, progress, notes), made on first use:
# importing rich.console took 13 ms, which `clasp fmt` and `clasp schema` (plain stdout writes) need not
# pay on a successful run (issue 19).
_CONSOLES = {
    "console": {"highlight": False},
    "err_console": {"stderr": True, "highlight": False, "soft_wrap": True},
}


def __getattr__(name: str) -> Console:
    """PEP 562: `from clasp_cli.commands._common import console` makes the console the first time."""
    if name in _CONSOLES:
        from rich.console import Console

        made = globals()[name] = Console(**_CONSOLES[name])
        return made
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _err_console() -> Console:
    """`err_console` from inside this module: a bare name does not reach the module's __getattr__."""
    made = globals().get("err_console")
    return made if made is not None else __getattr__("err_console")


# -q / -v (the root callback sets it): -1 quiet (no progress, notes or cycle lines; errors and warnings
# still), 0 normal, 1 verbose (notes the planner made, tracebacks of internal errors).
VERBOSITY = {"level": 0}


def quiet() -> bool:
    return VERBOSITY["level"] < 0


def verbose() -> bool:
    return VERBOSITY["level"] > 0


def note(message: str) -> None:
    """A non-essential line on stderr (suppressed by -q)."""
    if not quiet():
        _err_console().print(message, highlight=False)


def steps_column():
    """ "3/12" while the total is known, nothing before (instead of "0/None" while observing, planning)."""
    from rich.progress import ProgressColumn
    from rich.text import Text

    class Steps(ProgressColumn):
        def render(self, task) -> Text:  # noqa: ANN001 - rich's Task
            return Text("" if task.total is None else f"{int(task.completed)}/{int(task.total)}")

    return Steps()


def print_diagnostics(diagnostics: list[Diagnostic]) -> None:
    for diag in diagnostics:
        style = "red" if diag.is_error else "yellow"
        # each line made printable: a descriptor or a reply may carry terminal control sequences
        head, *rest = [printable(line, limit=500) for line in diag.render().split("\n")]
        _err_console().print(f"[{style}]{head}[/]" + "".join("\n" + line for line in rest))


def _escape(text: str) -> str:
    from rich.markup import escape

    return escape(text)


def fail(message: str, hint: str | None = None, code: int = EXIT_INVALID) -> typer.Exit:
    """Print an error (and hint) and return the Exit to raise: `raise fail(...)`."""
    _err_console().print(f"[red]error:[/] {printable(message)}")
    if hint:
        _err_console().print(f"  hint: {printable(hint)}")
    return typer.Exit(code)


def fail_dsl(exc: DslError) -> typer.Exit:
    print_diagnostics(exc.diagnostics)
    return typer.Exit(EXIT_INVALID)


def require_file(path: Path) -> None:
    """Missing inputs are usage errors (exit 2), as for any Unix tool."""
    if not path.exists():
        raise fail(f"{path}: no such file", code=EXIT_USAGE)
    if path.is_dir():
        raise fail(f"{path}: is a directory, expected a file", code=EXIT_USAGE)


def require_writable_dir(path: Path, option: str = "-o") -> None:
    """An output folder that exists or can be made, and takes a file: checked before any long work, so
    that an episode or a bench never runs only to fail at its end (exit 2 when it cannot be)."""
    import tempfile

    if path.exists() and not path.is_dir():
        raise fail(f"{option} {path}: is a file, expected a folder", "choose a folder name", code=EXIT_USAGE)
    try:
        path.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path, prefix=".clasp-write-check-"):
            pass
    except OSError as exc:
        raise fail(f"{option} {path}: cannot write there ({exc.strerror or exc})", code=EXIT_USAGE) from None


def print_json(data) -> None:
    from clasp_cli.secrets import scrub

    sys.stdout.write(scrub(json.dumps(data, indent=2)) + "\n")


def task_library():
    """The task library, or a clean exit with the located diagnostics of a broken task file."""
    from clasp_cli.dsl.task_library import default_tasks

    try:
        library = default_tasks()
    except DslError as exc:
        raise fail_dsl(exc) from None
    if not _warned["tasks"]:
        _warned["tasks"] = True
        for warning in library.warnings:
            _err_console().print(f"[yellow]warning:[/] {printable(warning)}")
    return library


_warned = {"tasks": False}  # the task library's warnings are printed once a process


def lookup_task(task_id: str):
    """A LoadedTask by id, or a usage error with a did-you-mean."""
    import difflib

    library = task_library()
    if task_id not in library:
        guess = difflib.get_close_matches(task_id, library.ids(), n=1)
        raise fail(
            f"unknown task {task_id!r}",
            f"did you mean {guess[0]}?" if guess else "see `clasp tasks list`",
            code=EXIT_USAGE,
        )
    return library[task_id]


def load_keypoints_file(path: Path):
    """A KeypointSet from a file, or a clean exit saying what the file should look like."""
    from pydantic import ValidationError

    from clasp_cli.dsl.keypoints import KeypointSet

    require_file(path)
    try:
        return KeypointSet.load(path)
    except ValidationError as exc:
        # Each problem at its field path ("keypoints.top left.u: Input should be a finite number").
        problems = [
            f"{'.'.join(str(p) for p in e['loc']) or '(top level)'}: {e['msg']}" for e in exc.errors()[:5]
        ]
        raise fail(
            f"{path}: not a valid keypoints file: " + "; ".join(problems),
            'expected {"garment": ..., "image_size": [w, h], "keypoints": {...}}',
        ) from None
    except (ValueError, OSError) as exc:
        raise fail(
            f"{path}: not a valid keypoints file: {str(exc).splitlines()[0]}",
            'expected {"garment": ..., "image_size": [w, h], "keypoints": {...}}',
        ) from None


# help texts are rich markup: a literal "[" is written "\\[" (tests/test_cli_help.py)
BACKEND_HELP = "Cloth physics: pybullet (default) or mujoco (the \\[mujoco] extra)."


def check_backend_option(name: str) -> str:
    """The --backend value when usable here; unknown is a usage error (2), a missing extra exit 1."""
    from clasp_cli.sim.backends import BACKENDS, BackendError, check_backend

    try:
        return check_backend(name).name
    except BackendError as exc:
        raise fail(str(exc), code=EXIT_USAGE if name not in BACKENDS else EXIT_INVALID) from None


def printable(text: str, limit: int = 2000) -> str:
    """Text from a file, a server or an exception, safe to print: control characters (ESC and OSC
    sequences, carriage returns) escaped, rich markup escaped, cut at `limit` characters."""
    from clasp_cli.secrets import scrub

    out = "".join(ch if ch.isprintable() or ch == " " else ascii(ch)[1:-1] for ch in scrub(text))
    if len(out) > limit:
        out = out[:limit] + f"... ({len(out) - limit} more characters)"
    return _escape(out)


def load_plan_file(path: Path | None):
    """The plan in `path` (None: no plan), or a clean exit with its located diagnostics."""
    if path is None:
        return None
    require_file(path)
    from clasp_cli.dsl.files import load_plan

    try:
        plan, _ = load_plan(path)
    except DslError as exc:
        raise fail_dsl(exc) from None
    return plan
