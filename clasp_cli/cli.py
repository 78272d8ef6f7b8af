"""The `clasp` command line: argument parsing, rich output and exit codes only.

Every command lives in clasp_cli/commands/; this module just assembles them and is the one error
boundary. Exit codes everywhere: 0 ok, 1 bad input / failed validation, 2 usage error, 3 (run, bench)
executed but the task failed, 70 an internal error (a bug: a short line, the traceback with --debug),
130 interrupted (Ctrl-C), 143 terminated (SIGTERM: unwound like Ctrl-C, so worker pools stop and
finished work is kept).
"""

from __future__ import annotations

import os
import signal
import sys

import typer

from clasp_cli import __version__


def _version(value: bool) -> None:
    if value:
        typer.echo(f"clasp {__version__}")
        raise typer.Exit(0)


EXIT_INTERNAL, EXIT_INTERRUPTED, EXIT_TERMINATED = 70, 130, 143


class Terminated(KeyboardInterrupt):
    """SIGTERM, as an exception in the main thread: every `except KeyboardInterrupt` and `finally` on
    the way out runs as for Ctrl-C (a bench's workers are stopped, its store keeps finished trials).
    Python's default for SIGTERM ends the process on the spot, which left a bench's worker processes
    running trials for nobody."""


_terminated = {"by_signal": False}


def _raise_terminated(_signum: int, _frame: object) -> None:
    # typer turns every KeyboardInterrupt into exit 130 on its way out: this is how main tells them apart
    _terminated["by_signal"] = True
    raise Terminated


_debug = {"on": False}


def _root(
    version: bool = typer.Option(
        False, "--version", callback=_version, is_eager=True, help="Print the version."
    ),
    debug: bool = typer.Option(
        False, "--debug", help="On an internal error, print the full traceback (also: CLASP_DEBUG=1)."
    ),
    quiet: bool = typer.Option(
        False,
        "-q",
        "--quiet",
        help="No progress, notes or per-cycle lines on stderr (errors and warnings stay).",
    ),
    verbose: bool = typer.Option(
        False, "-v", "--verbose", help="More on stderr: the planner's notes, tracebacks of internal errors."
    ),
) -> None:
    """CLASP command line."""
    from clasp_cli.commands._common import VERBOSITY

    if quiet and verbose:
        raise typer.BadParameter("-q and -v exclude each other")
    VERBOSITY["level"] = -1 if quiet else (1 if verbose else 0)
    _debug["on"] = debug or verbose


def _new_app() -> typer.Typer:
    """The root of the command line, with no command yet."""
    root = typer.Typer(
        name="clasp",
        help="CLASP: general-purpose robot clothes manipulation with semantic keypoints.\n\n"
        "Plan in a declarative language over keypoints, execute in a PyBullet cloth world, measure success.",
        no_args_is_help=True,
        add_completion=True,  # --install-completion / --show-completion: task ids, garments, every choice
        rich_markup_mode="rich",
        pretty_exceptions_enable=False,
    )
    root.callback()(_root)
    return root


def _full_app() -> typer.Typer:
    # Imported here, not at the top, so each command module stays the single place that defines it.
    from clasp_cli.commands import register_all

    root = _new_app()
    register_all(root)
    return root


def __getattr__(name: str) -> typer.Typer:
    """`clasp_cli.cli.app`, every command registered, built on first use (PEP 562): `main` builds only
    the command a command line names, and need not pay for the others."""
    if name == "app":
        built = globals()["app"] = _full_app()
        return built
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


# The root options that take no value: a command line of these, then a command name, names its command.
_ROOT_FLAGS = frozenset({"--debug", "-q", "--quiet", "-v", "--verbose"})


def _registered_names(root: typer.Typer) -> set[str]:
    from typer.main import get_command_name

    names = {c.name or get_command_name(c.callback.__name__) for c in root.registered_commands if c.callback}
    return names | {g.name for g in root.registered_groups if g.name}


def app_for(argv: list[str]) -> typer.Typer:
    """The app to run `argv` with: when it plainly names a command (root flags, then the name), a root
    with that command's module alone. Building the click command of every command module took 18 ms and
    importing them 8 ms, of the 290 ms `clasp validate` took (issue 19); help, usage and errors of
    the command are the same. Anything else (`clasp --help`, a misspelt command that gets a
    did-you-mean, shell completion) gets the whole app."""
    from clasp_cli.commands import COMMAND_MODULES

    if any(key.startswith("_") and key.endswith("_COMPLETE") for key in os.environ):
        return _full_app()  # typer's completion: it may complete any command
    for token in argv:
        if token in _ROOT_FLAGS:
            continue
        if token not in COMMAND_MODULES:
            break
        import importlib

        root = _new_app()
        importlib.import_module(f"clasp_cli.commands.{token}").register(root)
        if _registered_names(root) == {token}:
            return root
        break
    return _full_app()


def main() -> None:
    """The console entry point: every exception that is not an expected, reported failure is a bug,
    shown as one line (no traceback unless --debug) with its own exit code, so scripts can tell a crash
    from an invalid input."""
    if signal.getsignal(signal.SIGTERM) is signal.SIG_DFL:  # a host that set its own keeps it
        signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        app_for(sys.argv[1:])()
    except (Terminated, SystemExit) as exc:
        if isinstance(exc, SystemExit) and not _terminated["by_signal"]:
            raise
        sys.stderr.write("terminated\n")
        sys.exit(EXIT_TERMINATED)
    except KeyboardInterrupt:
        sys.stderr.write("interrupted\n")
        sys.exit(EXIT_INTERRUPTED)
    except Exception as exc:  # noqa: BLE001 - the boundary: whatever escaped a command
        if _debug["on"] or os.environ.get("CLASP_DEBUG", "") not in ("", "0"):
            import traceback

            traceback.print_exc()
        from clasp_cli.commands._common import err_console, printable

        err_console.print(
            f"[red]internal error:[/] {printable(f'{type(exc).__name__}: {exc}', limit=300)}\n"
            "  hint: this is a bug in clasp; run the same command with --debug for the traceback and "
            "report it"
        )
        sys.exit(EXIT_INTERNAL)
