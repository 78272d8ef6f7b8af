"""Every command's --help shows its text whole: nothing in square brackets is eaten as markup, and a piped
`tasks list` prints task ids in full."""

from __future__ import annotations

import re

import pytest
import typer
from typer.testing import CliRunner

from clasp_cli import cli

BRACKETED = re.compile(r"\[[^\]\[]+\]")


def _is_markup(bracketed: str) -> bool:
    """[bold], [/], [dim red]: rich markup the help means to apply, not text to show."""
    from rich.errors import StyleSyntaxError
    from rich.style import Style

    inner = bracketed[1:-1]
    if inner.startswith("/"):
        return True
    try:
        Style.parse(inner)
    except StyleSyntaxError:
        return False
    return True


def _commands(command, path: tuple[str, ...] = ()):
    yield path, command
    for name, sub in (getattr(command, "commands", None) or {}).items():  # a group's subcommands
        yield from _commands(sub, (*path, name))


def _source_texts(command) -> list[str]:
    texts = [command.help or ""]
    texts += [getattr(p, "help", None) or "" for p in command.params]
    return [t.replace("\\[", "[") for t in texts]  # an escaped bracket is text, as it should show


ROOT = typer.main.get_command(cli.app)
COMMANDS = [(path, command) for path, command in _commands(ROOT)]


@pytest.mark.parametrize("path, command", COMMANDS, ids=[" ".join(p) or "clasp" for p, _ in COMMANDS])
def test_help_keeps_bracketed_text(path, command):
    result = CliRunner().invoke(cli.app, [*path, "--help"], terminal_width=400)
    assert result.exit_code == 0, result.output
    shown = " ".join(result.output.replace("│", " ").split())
    for text in _source_texts(command):
        for bracketed in BRACKETED.findall(" ".join(text.split())):
            if _is_markup(bracketed):
                continue
            assert bracketed in shown, f"{' '.join(path)} --help lost {bracketed!r}"


def test_the_help_test_sees_bracketed_text():
    """The check above has something to check: some help texts name extras or env vars in brackets."""
    found = [
        b for _, c in COMMANDS for t in _source_texts(c) for b in BRACKETED.findall(t) if not _is_markup(b)
    ]
    assert any("mujoco" in b or "embed" in b or "ray" in b for b in found), found


def test_piped_tasks_list_prints_whole_ids():
    result = CliRunner().invoke(cli.app, ["tasks", "list"], terminal_width=80)
    assert result.exit_code == 0
    assert "fold-towel-diagonal-other" in result.output and "fold-trousers-storage" in result.output


@pytest.mark.parametrize(
    "args, choices",
    [
        (["run", "--task", "fold-towel", "--keypoints", "foo"], ("oracle", "model")),
        (["run", "--task", "fold-towel", "--planner", "foo"], ("embedded", "llm")),
        (["run", "--task", "fold-towel", "--backend", "foo"], ("pybullet", "mujoco")),
        (["bench", "--keypoints", "foo"], ("oracle", "model")),
        (["bench", "--planner", "foo"], ("embedded", "llm")),
        (["bench", "--executor", "foo"], ("local", "ray")),
        (["bench", "--backend", "foo"], ("pybullet", "mujoco")),
        (["plan", "fold the towel", "--format", "foo"], ("text", "yaml")),
        (["plan", "fold the towel", "--planner", "foo"], ("embedded", "llm")),
        (["plan", "fold the towel", "--constrain", "foo"], ("none", "grammar", "json")),
        (["fmt", "examples/fold_towel.clasp", "--to", "foo"], ("clasp", "yaml")),
        (["sim", "render", "--garment", "towel", "--state", "foo"], ("flat", "rotated", "crumpled")),
        (["sim", "render", "--garment", "sweater"], ("towel", "tshirt", "trousers", "skirt")),
        (["run", "--task", "fold-towel", "--constrain", "foo"], ("none", "grammar", "json")),
        (
            ["run", "--task", "fold-towel", "--server", "foo"],
            ("auto", "llamacpp", "vllm", "ollama", "openai"),
        ),
        (["bench", "--server", "foo"], ("auto", "llamacpp", "vllm", "ollama", "openai")),
        (["plan", "fold the towel", "--server", "foo"], ("auto", "llamacpp", "vllm", "ollama")),
        (["schema", "foo"], ("plan", "task", "primitive", "keypoints")),
        (["tasks", "new", "fold-towel-x", "--family", "foo", "--garment", "towel"], ("fold", "flatten")),
        (["tasks", "list", "--format", "foo"], ("table", "plain", "json")),
        (["dataset", "show", ".", "--split", "foo"], ("train", "val", "test")),
        (["eval", "keypoints", "--data", ".", "--split", "foo"], ("train", "val", "test")),
        (["sim", "render", "--garment", "towel", "--backend", "foo"], ("pybullet", "mujoco")),
    ],
    ids=lambda v: " ".join(v) if isinstance(v, list) else None,
)
def test_a_closed_option_rejects_a_bad_value_with_the_usage_code_and_its_choices(
    args, choices, tmp_path, repo
):
    args = [str(repo / a) if a.startswith("examples/") else a for a in args]
    if args[0] == "sim":
        args += ["-o", str(tmp_path / "out.png")]
    result = CliRunner().invoke(cli.app, args)
    assert result.exit_code == 2, result.output
    shown = " ".join(result.output.replace("│", " ").split())
    assert all(choice in shown for choice in choices), shown


def test_the_cli_choices_are_the_sets_the_code_defines():
    """_choices.py keeps literals (for a fast `clasp --help`); each must equal its source of truth."""
    from typing import get_args

    from clasp_cli.commands import _choices as ch
    from clasp_cli.dsl.schema import SCHEMAS
    from clasp_cli.dsl.task_spec import FAMILIES
    from clasp_cli.garments.ontology import CATEGORIES
    from clasp_cli.planning.factory import PLANNERS
    from clasp_cli.planning.llm.servers import SERVERS
    from clasp_cli.sim.backends import BACKENDS

    assert get_args(ch.PlannerName) == PLANNERS
    assert get_args(ch.ServerName) == SERVERS
    assert set(get_args(ch.BackendName)) == set(BACKENDS)
    assert get_args(ch.FamilyName) == FAMILIES
    assert set(get_args(ch.SchemaKind)) == set(SCHEMAS)
    assert set(ch.GARMENTS) == set(CATEGORIES)


@pytest.mark.parametrize("path, command", COMMANDS, ids=[" ".join(p) or "clasp" for p, _ in COMMANDS])
def test_every_option_says_what_it_does_and_every_command_shows_examples(path, command):
    if getattr(command, "commands", None):  # a group: its commands are checked one by one
        return
    quiet = {"help", "install_completion", "show_completion"}
    missing = [p.name for p in command.params if not (getattr(p, "help", None) or p.name in quiet)]
    assert not missing, f"{' '.join(path)}: options without help: {missing}"
    text = (command.help or "") + (getattr(command, "epilog", None) or "")
    assert "Example" in text, f"{' '.join(path)} --help has no examples"


def test_shell_completion_offers_task_ids_and_garments():
    from clasp_cli.commands._choices import complete_garment, complete_task_id

    assert "fold-towel-diagonal-other" in complete_task_id("fold-towel-d")
    assert complete_garment("t") == ["towel", "tshirt", "trousers"]
    result = CliRunner().invoke(cli.app, ["--show-completion", "bash"], env={"SHELL": "/bin/bash"})
    assert result.exit_code == 0 and "complete" in result.output


def test_quiet_drops_notes_but_keeps_results_and_warnings():
    runner = CliRunner()
    normal = runner.invoke(cli.app, ["plan", "fold the towle"])
    quiet = runner.invoke(cli.app, ["-q", "plan", "fold the towle"])
    assert normal.exit_code == quiet.exit_code == 0
    assert "read 'towle' as 'towel'" in normal.stderr and "read 'towle'" not in quiet.stderr
    assert normal.stdout == quiet.stdout and quiet.stdout.startswith("# fold the towle")
    lenient = runner.invoke(cli.app, ["-q", "plan", "fold the towel slowly", "--lenient"])
    assert "warning:" in lenient.stderr  # a warning is not a note
    assert runner.invoke(cli.app, ["-q", "-v", "tasks", "list"]).exit_code == 2


def test_tasks_list_formats():
    import json

    runner = CliRunner()
    plain = runner.invoke(cli.app, ["tasks", "list", "fold-towel*", "--format", "plain"]).stdout.splitlines()
    assert plain[0].split("\t")[0] == "id" and all(len(line.split("\t")) == 6 for line in plain)
    listed = json.loads(runner.invoke(cli.app, ["tasks", "list", "fold-towel*", "--format", "json"]).stdout)
    assert [t["id"] for t in listed] == [line.split("\t")[0] for line in plain[1:]]
