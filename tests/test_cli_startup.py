"""The light commands start fast (issue 19): they import nothing heavy, and `main` builds only the command
a command line names, with the same help as the whole app's."""

from __future__ import annotations

import re
import subprocess
import sys

import pytest
from typer.testing import CliRunner

from clasp_cli import cli
from clasp_cli.commands import COMMAND_MODULES

LIGHT = [
    ["validate", "examples/fold_towel.clasp"],
    ["validate", "tasks/fold-towel.yaml"],
    ["fmt", "examples/fold_towel.clasp"],
    ["schema", "plan"],
    ["tasks", "list"],
]
HEAVY = ("numpy", "torch", "cv2", "pybullet", "mujoco", "toppra", "matplotlib")
IMPORTED = re.compile(r"^import time:\s+\d+ \|\s+\d+ \|\s*([\w.]+)\s*$", re.MULTILINE)


def imported_modules(argv: list[str], cwd) -> set[str]:
    """Every module `python -X importtime -m clasp_cli ARGV` imported (the entry point users run)."""
    out = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "clasp_cli", *argv],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    return set(IMPORTED.findall(out.stderr))


@pytest.mark.parametrize("argv", LIGHT, ids=" ".join)
def test_light_commands_import_nothing_heavy(repo, argv):
    modules = imported_modules(argv, repo)
    assert "clasp_cli.dsl.plan_text" in modules or argv[0] != "validate"  # the parse sees imports
    heavy = sorted(m for m in modules if m.split(".")[0] in HEAVY)
    assert heavy == [], f"clasp {' '.join(argv)} imported {heavy}"


def test_validating_a_yaml_plan_imports_nothing_heavy(repo, tmp_path):
    plan = tmp_path / "plan.yaml"
    assert (
        subprocess.run(
            [sys.executable, "-m", "clasp_cli", "fmt", "examples/fold_towel.clasp", "-o", str(plan)], cwd=repo
        ).returncode
        == 0
    )
    heavy = sorted(m for m in imported_modules(["validate", str(plan)], repo) if m.split(".")[0] in HEAVY)
    assert heavy == []


@pytest.mark.parametrize("argv", [["fmt", "examples/fold_towel.clasp"], ["schema", "plan"]], ids=" ".join)
def test_commands_that_write_plain_text_do_not_load_rich_console(repo, argv):
    """Their consoles are made on first use (commands/_common.py): rich.console cost 13 ms to import."""
    assert "rich.console" not in imported_modules(argv, repo)


def test_the_import_parse_sees_a_heavy_import(repo):
    out = subprocess.run(
        [sys.executable, "-X", "importtime", "-c", "import numpy"], capture_output=True, text=True, timeout=60
    )
    assert "numpy" in IMPORTED.findall(out.stderr)


def _help(app, argv: list[str]) -> str:
    result = CliRunner().invoke(app, argv, terminal_width=120)
    assert result.exit_code == 0, result.output
    return result.output


@pytest.mark.parametrize("name", COMMAND_MODULES)
def test_a_command_alone_has_the_whole_apps_help(name):
    alone = cli.app_for(["-q", name, "--help"])
    every = cli._registered_names(cli.app)
    if name not in every:  # a module whose command has another name (evaluate: `clasp eval`)
        assert cli._registered_names(alone) == every
        return
    assert cli._registered_names(alone) == {name}
    assert _help(alone, [name, "--help"]) == _help(cli.app, [name, "--help"])
    for sub in ("list", "show", "new") if name == "tasks" else ():
        assert _help(alone, [name, sub, "--help"]) == _help(cli.app, [name, sub, "--help"])


def test_the_light_commands_come_alone():
    for name in ("validate", "fmt", "schema", "tasks"):
        assert cli._registered_names(cli.app_for([name])) == {name}


@pytest.mark.parametrize(
    "argv",
    [[], ["--help"], ["--version"], ["valdate", "x"], ["eval", "--help"], ["--show-completion", "bash"]],
    ids=repr,
)
def test_other_command_lines_get_every_command(argv):
    assert cli._registered_names(cli.app_for(argv)) == cli._registered_names(cli.app)


def test_completion_gets_every_command(monkeypatch):
    monkeypatch.setenv("_CLASP_COMPLETE", "complete_bash")
    assert cli._registered_names(cli.app_for(["validate"])) == cli._registered_names(cli.app)
